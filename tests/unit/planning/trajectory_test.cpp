#include "arm/planning/trajectory.hpp"

#include <gtest/gtest.h>

#include <random>

namespace arm {
namespace {

JointLimits uniform_limits(double v_deg, double a_deg) {
    JointLimits l;
    l.max_speed = JointVector::Constant(kThesisJointCount, deg_to_rad(v_deg));
    l.max_accel = JointVector::Constant(kThesisJointCount, deg_to_rad(a_deg));
    return l;
}

JointVector only_joint(int j, double deg) {
    JointVector q = JointVector::Zero(kThesisJointCount);
    q[j] = deg_to_rad(deg);
    return q;
}

TEST(Trajectory, HandWorkedDurations) {
    const JointLimits l = uniform_limits(45, 90);
    // Trapezoid, 90 deg at 45 deg/s, 90 deg/s²: 0.5 s up, 1.5 s cruise, 0.5 s down = 2.5 s.
    EXPECT_NEAR(plan_segment(JointVector::Zero(kThesisJointCount), only_joint(0, 90), l, Profile::trapezoid).duration,
                2.5, 1e-12);
    // Triangle, 10 deg < v²/a = 22.5 deg: 2 √(10/90) s.
    EXPECT_NEAR(plan_segment(JointVector::Zero(kThesisJointCount), only_joint(2, -10), l, Profile::trapezoid).duration,
                2.0 * std::sqrt(10.0 / 90.0), 1e-12);
    // Quintic, 90 deg: speed-bound 15/8 · 90/45 = 3.75 s (accel-bound √(10/√3 · 1) = 2.40 s).
    EXPECT_NEAR(plan_segment(JointVector::Zero(kThesisJointCount), only_joint(4, 90), l, Profile::quintic).duration,
                3.75, 1e-12);
    // No motion: no time.
    EXPECT_EQ(plan_segment(only_joint(1, 5), only_joint(1, 5), l, Profile::trapezoid).duration, 0.0);
    // A quantum rounds up to whole samples (50 Hz: 2.5 s is already whole; 2√(1/9) s is not).
    EXPECT_NEAR(plan_segment(JointVector::Zero(kThesisJointCount), only_joint(0, 90), l, Profile::trapezoid, 0, 0.02).duration,
                2.5, 1e-12);
    Segment s = plan_segment(JointVector::Zero(kThesisJointCount), only_joint(2, -10), l, Profile::trapezoid, 0, 0.02);
    EXPECT_NEAR(s.duration, 0.68, 1e-12);
}

// Fixed-seed property test over random moves with the models' own limits and both profiles:
// limits never exceeded, endpoints exact, position and velocity continuous, all joints arrive
// together, velocity is the derivative of position.
TEST(Trajectory, LimitsEndpointsContinuityAndSynchronisation) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (const char* name : {"ai-arm", "dc-arm"}) {
        const Model m = *builtin_model(name);
        const JointLimits l = model_limits(m);
        for (Profile p : {Profile::trapezoid, Profile::quintic}) {
            for (int trial = 0; trial < 40; ++trial) {
                JointVector a(kThesisJointCount), b(kThesisJointCount);
                for (int j = 0; j < kThesisJointCount; ++j) {
                    a[j] = angle(rng);
                    b[j] = trial % 5 == 0 && j == 2 ? a[j] : angle(rng);  // some joints still
                }
                const double quantum = trial % 2 ? 0.01 : 0.0;
                Segment s = plan_segment(a, b, l, p, 0, quantum);
                ASSERT_GT(s.duration, 0);
                if (quantum > 0) {
                    EXPECT_NEAR(std::remainder(s.duration, quantum), 0.0, 1e-9);
                }
                EXPECT_EQ(evaluate(s, 0).q, a);
                EXPECT_EQ(evaluate(s, s.duration).q, b);
                EXPECT_EQ(evaluate(s, s.duration + 1).q, b);
                EXPECT_EQ(evaluate(s, s.duration).v, JointVector::Zero(kThesisJointCount));
                const JointState pk = peaks(s);
                const int n = 2000;
                const double dt = s.duration / n;
                JointState prev = evaluate(s, 0);
                EXPECT_LT(prev.v.cwiseAbs().maxCoeff(), 1e-12);
                for (int i = 1; i <= n; ++i) {
                    const double t = s.duration * i / n;
                    JointState st = evaluate(s, t);
                    for (int j = 0; j < kThesisJointCount; ++j) {
                        const double vmax = l.max_speed[j] * (1 + 1e-9), amax = l.max_accel[j] * (1 + 1e-9);
                        ASSERT_LE(std::abs(st.v[j]), vmax) << name << " joint " << j << " t " << t;
                        ASSERT_LE(std::abs(st.a[j]), amax) << name << " joint " << j << " t " << t;
                        ASSERT_LE(std::abs(st.v[j]), pk.v[j] * (1 + 1e-9) + 1e-12);
                        // Position continuity: no jump larger than the speed limit allows.
                        ASSERT_LE(std::abs(st.q[j] - prev.q[j]), vmax * dt + 1e-12);
                        // Velocity continuity: no jump larger than the acceleration limit allows.
                        ASSERT_LE(std::abs(st.v[j] - prev.v[j]), amax * dt + 1e-9);
                        // Velocity is the derivative of position (trapezoid rule, O(dt²)·a').
                        const double fd = (st.q[j] - prev.q[j]) / dt;
                        ASSERT_NEAR(fd, 0.5 * (st.v[j] + prev.v[j]),
                                    (p == Profile::quintic ? 1.0 : 0.5) * amax * dt + 1e-9);
                        // Synchronised: no moving joint is at its end before the segment ends.
                        if (i < n && std::abs(b[j] - a[j]) > 1e-9) {
                            ASSERT_GT(std::abs(st.q[j] - b[j]), 0.0) << j;
                        }
                    }
                    prev = st;
                }
                // The slowest joint uses its limit: its peak speed or acceleration reaches it
                // (without a quantum, which may stretch the move).
                if (quantum == 0) {
                    bool at_limit = false;
                    for (int j = 0; j < kThesisJointCount; ++j)
                        at_limit = at_limit || pk.v[j] > l.max_speed[j] * (1 - 1e-6) ||
                                   (pk.a[j] > l.max_accel[j] * (1 - 1e-6) &&
                                    (p == Profile::quintic || pk.v[j] * s.duration > 0));
                    EXPECT_TRUE(at_limit) << name << " trial " << trial;
                }
            }
        }
    }
}

TEST(Trajectory, QuinticEndsWithZeroAcceleration) {
    const JointLimits l = uniform_limits(100, 200);
    Segment s = plan_segment(JointVector::Zero(kThesisJointCount), JointVector::Constant(kThesisJointCount, 1.0), l, Profile::quintic);
    JointState end = evaluate(s, s.duration * (1 - 1e-9));
    JointState start = evaluate(s, s.duration * 1e-9);
    EXPECT_LT(end.a.cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT(start.a.cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NEAR(evaluate(s, s.duration / 2).q[0], 0.5, 1e-12);  // symmetric about the middle
}

}  // namespace
}  // namespace arm
