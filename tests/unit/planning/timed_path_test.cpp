#include "arm/planning/timed_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <random>

#include "arm/model/model.hpp"

namespace arm {
namespace {

constexpr int kJoints = kThesisJointCount;

JointLimits limits_deg(double v_deg_s, double a_deg_s2) {
    JointLimits l;
    l.max_speed = JointVector::Constant(kJoints, deg_to_rad(v_deg_s));
    l.max_accel = JointVector::Constant(kJoints, deg_to_rad(a_deg_s2));
    return l;
}

TimedWaypoint at(double t, std::initializer_list<double> deg) {
    TimedWaypoint w{t, JointVector::Zero(kJoints)};
    int j = 0;
    for (double d : deg) w.q[j++] = deg_to_rad(d);
    return w;
}

// The test's own finite differences (not the library's): segment velocities [rad/s], and the
// acceleration at each waypoint, the change of velocity over the mean duration of the segments
// around it, the arm still before the first waypoint and after the last.
std::vector<JointVector> velocities(const std::vector<TimedWaypoint>& p) {
    std::vector<JointVector> v;
    for (size_t k = 0; k + 1 < p.size(); ++k) v.push_back((p[k + 1].q - p[k].q) / (p[k + 1].t - p[k].t));
    return v;
}
std::vector<JointVector> accelerations(const std::vector<TimedWaypoint>& p) {
    const std::vector<JointVector> v = velocities(p);
    std::vector<JointVector> a;
    const JointVector rest = JointVector::Zero(kJoints);
    for (size_t i = 0; i < p.size(); ++i) {
        const JointVector& before = i > 0 ? v[i - 1] : rest;
        const JointVector& after = i < v.size() ? v[i] : rest;
        const double d_before = i > 0 ? p[i].t - p[i - 1].t : p[1].t - p[0].t;
        const double d_after = i < v.size() ? p[i + 1].t - p[i].t : d_before;
        a.push_back((after - before) / (0.5 * (d_before + d_after)));
    }
    return a;
}

TEST(TimedPath, WithinTheLimitsTheTimesAreKeptExactly) {
    // A rest-to-rest bump q = A (1 - cos(2π t / P)) / 2, A = 20 deg, P = 2 s, sampled every 10 ms
    // from t = 12.345 s: peak speed A π / P = 31.4 deg/s, peak acceleration A/2 (2π/P)² = 98.7
    // deg/s², far within 100 deg/s and 1000 deg/s²; the first step's 0.49 deg/s from rest over
    // 10 ms is 49 deg/s².
    std::vector<TimedWaypoint> p;
    for (int k = 0; k <= 200; ++k) {
        const double t = 12.345 + 0.01 * k;
        const double q = 10 * (1 - std::cos(2 * kPi * 0.01 * k / 2));
        p.push_back(at(t, {q, -q, 0.5 * q, 0, q}));
    }
    const RetimeResult r = retime_path(p, limits_deg(100, 1000));
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.stretched_segments, 0);
    EXPECT_EQ(r.segments, 200);
    EXPECT_EQ(r.added_time, 0.0);
    EXPECT_FALSE(r.uniform_stretch);
    ASSERT_EQ(r.path.size(), p.size());
    for (size_t k = 0; k < p.size(); ++k) {
        EXPECT_EQ(r.path[k].t, p[k].t) << k;
        EXPECT_EQ(r.path[k].q, p[k].q) << k;
    }
}

TEST(TimedPath, ATooFastSegmentTakesExactlyWhatItsFastestJointNeeds) {
    // Joint 1 limited to 100 deg/s, joint 3 to 10 deg/s (accelerations out of the way):
    // segment 1, joint 3 moves -2 deg in 0.1 s = 20 deg/s: needs 2/10 = 0.2 s (+0.1 s);
    // segment 2, joint 1 moves 30 deg in 0.1 s = 300 deg/s: needs 30/100 = 0.3 s (+0.2 s).
    // Times 0, 0.2, 0.5 s; two segments stretched, +0.3 s.
    JointLimits l = limits_deg(100, 1e7);
    l.max_speed[2] = deg_to_rad(10);
    const std::vector<TimedWaypoint> p{at(0, {0, 0, 0}), at(0.1, {5, 0, -2}), at(0.2, {35, 0, -2})};
    const RetimeResult r = retime_path(p, l);
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.path.size(), 3u);
    EXPECT_EQ(r.path[0].t, 0.0);
    EXPECT_NEAR(r.path[1].t, 0.2, 1e-12);
    EXPECT_NEAR(r.path[2].t, 0.5, 1e-12);
    EXPECT_EQ(r.stretched_segments, 2);
    EXPECT_NEAR(r.added_time, 0.3, 1e-12);
    const std::vector<JointVector> v = velocities(r.path);
    EXPECT_NEAR(rad_to_deg(v[0][2]), -10, 1e-9);  // joint 3 at its limit
    EXPECT_NEAR(rad_to_deg(v[1][0]), 100, 1e-9);  // joint 1 at its limit
    for (size_t k = 0; k < p.size(); ++k) EXPECT_EQ(r.path[k].q, p[k].q);
}

TEST(TimedPath, AnAccelerationSpikeStretchesTheSegmentsAroundIt) {
    // 1 deg in the second of two 10 ms steps, limits 1000 deg/s and 1000 deg/s²: at waypoint 2
    // the velocity jumps 0 -> 100 deg/s over a mean 10 ms, 10000 deg/s², ten times the limit.
    // Both segments times √10 -> 31.623 ms: the jump is 1/0.031623 = 31.623 deg/s over 31.623 ms
    // = 1000 deg/s², and stopping at the end, 31.623 deg/s over 31.623 ms, the same: both at the
    // limit. Added 2 (31.623 - 10) = 43.246 ms.
    const std::vector<TimedWaypoint> p{at(0, {0}), at(0.01, {0}), at(0.02, {1})};
    const RetimeResult r = retime_path(p, limits_deg(1000, 1000));
    ASSERT_TRUE(r.ok()) << r.error;
    const double d = 0.01 * std::sqrt(10.0);
    EXPECT_NEAR(r.path[1].t, d, 1e-9);
    EXPECT_NEAR(r.path[2].t, 2 * d, 1e-9);
    EXPECT_EQ(r.stretched_segments, 2);
    EXPECT_NEAR(r.added_time, 2 * (d - 0.01), 1e-9);
    const std::vector<JointVector> a = accelerations(r.path);
    EXPECT_NEAR(rad_to_deg(a[1][0]), 1000, 1e-6);
    EXPECT_NEAR(rad_to_deg(a[2][0]), -1000, 1e-6);
    EXPECT_LE(std::abs(rad_to_deg(a[1][0])), 1000.0);
}

// Random recordings with the ai-arm's limits (382 deg/s, 1000 deg/s²), fixed seed: smooth
// motions (sums of sines, up to 20 deg at up to 6 rad/s: 720 deg/s²) sampled every 5 to 20 ms,
// with one waypoint in 40 thrown up to 40 deg off (a spike). After retiming no velocity and no
// waypoint acceleration exceeds its limit, times strictly increase, the positions stay, and the
// count and added time are what the times show. Both ways of repairing the acceleration: local
// (the default), which leaves the smooth stretches as recorded, and the uniform fallback
// (budget 0), which stretches every segment.
TEST(TimedPath, RetimedRandomPathsKeepEveryLimit) {
    const JointLimits l = model_limits(*builtin_model("ai-arm"));
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<double> amplitude(0, deg_to_rad(20)), omega(0.5, 6), phase(0, 2 * kPi);
    std::uniform_real_distribution<double> spike(-deg_to_rad(40), deg_to_rad(40));
    std::uniform_real_distribution<double> dt(0.005, 0.02);
    std::uniform_int_distribution<int> one_in(0, 39);
    for (double budget : {64.0, 0.0}) {
        long kept = 0;
        for (int trial = 0; trial < 30; ++trial) {
            std::array<double, kJoints> amp{}, w{}, ph{};
            for (int j = 0; j < kJoints; ++j) amp[j] = amplitude(rng), w[j] = omega(rng), ph[j] = phase(rng);
            std::vector<TimedWaypoint> p;
            double t = 1.5;
            for (int k = 0; k < 300; ++k, t += dt(rng)) {
                TimedWaypoint wp{t, JointVector::Zero(kJoints)};
                for (int j = 0; j < kJoints; ++j) wp.q[j] = amp[j] * std::sin(w[j] * t + ph[j]);
                if (one_in(rng) == 0) wp.q[one_in(rng) % kJoints] += spike(rng);
                p.push_back(wp);
            }
            const RetimeResult r = retime_path(p, l, {.smooth_window = 0, .local_stretches_per_waypoint = budget});
            ASSERT_TRUE(r.ok()) << r.error;
            ASSERT_EQ(r.path.size(), p.size());
            EXPECT_EQ(r.uniform_stretch, budget == 0);
            const std::vector<JointVector> v = velocities(r.path), a = accelerations(r.path);
            long stretched = 0;
            for (size_t k = 0; k < p.size(); ++k) {
                EXPECT_EQ(r.path[k].q, p[k].q);
                if (k == 0) continue;
                ASSERT_GT(r.path[k].t, r.path[k - 1].t) << k;
                if (r.path[k].t - r.path[k - 1].t > (p[k].t - p[k - 1].t) * (1 + 1e-9)) ++stretched;
                for (int j = 0; j < kJoints; ++j)
                    ASSERT_LE(std::abs(v[k - 1][j]), l.max_speed[j] * (1 + 1e-9)) << trial << " segment " << k;
            }
            for (size_t i = 0; i < a.size(); ++i)
                for (int j = 0; j < kJoints; ++j)
                    ASSERT_LE(std::abs(a[i][j]), l.max_accel[j] * (1 + 1e-9)) << trial << " waypoint " << i;
            EXPECT_EQ(r.stretched_segments, stretched);
            EXPECT_GT(stretched, 0);  // every trial has a spike or a start from rest to repair
            EXPECT_NEAR(r.added_time, (r.path.back().t - r.path.front().t) - (p.back().t - p.front().t), 1e-9);
            EXPECT_EQ(r.path.front().t, 1.5);
            kept += r.segments - stretched;
        }
        if (budget > 0)
            EXPECT_GT(kept, 30 * 299 / 2);  // local: most segments as recorded
        else
            EXPECT_EQ(kept, 0);  // uniform: every one slower
    }
}

TEST(TimedPath, SmoothingKeepsAConstantPathAndARamp) {
    std::vector<TimedWaypoint> constant, ramp;
    double t = 0;
    for (int k = 0; k < 50; ++k) {
        constant.push_back(at(t, {12, -3, 0, 7, 1}));
        ramp.push_back(at(t, {2 * t + 1, -30 * t, 0, 0, 0}));  // deg, t in s
        t += k % 3 == 0 ? 0.013 : 0.007;  // uneven steps: the mean is over time, not samples
    }
    for (double window : {0.0, 0.01, 0.05, 0.4, 10.0}) {
        const std::vector<TimedWaypoint> c = smooth_path(constant, window), r = smooth_path(ramp, window);
        ASSERT_EQ(c.size(), constant.size());
        for (size_t k = 0; k < c.size(); ++k) {
            EXPECT_EQ(c[k].t, constant[k].t);
            EXPECT_EQ(r[k].t, ramp[k].t);
            for (int j = 0; j < kJoints; ++j) {
                EXPECT_NEAR(c[k].q[j], constant[k].q[j], 1e-12) << window << " " << k;
                EXPECT_NEAR(r[k].q[j], ramp[k].q[j], 1e-12) << window << " " << k;
            }
        }
        EXPECT_EQ(r.front().q, ramp.front().q);  // the ends are kept exactly
        EXPECT_EQ(r.back().q, ramp.back().q);
    }
}

TEST(TimedPath, SmoothingASpikeHandWorked) {
    // q = 0, 0, 1, 0, 0 at t = 0..4 s, window 2 s. At t = 2 the mean over [1, 3] is the triangle's
    // area 1 over 2 s = 0.5; at t = 1 over [0, 2]: half of it, 0.5 / 2 = 0.25; the same at t = 3.
    const std::vector<TimedWaypoint> p{at(0, {0}), at(1, {0}), at(2, {1}), at(3, {0}), at(4, {0})};
    const std::vector<TimedWaypoint> s = smooth_path(p, 2);
    const double one = deg_to_rad(1);
    EXPECT_EQ(s[0].q[0], 0.0);
    EXPECT_NEAR(s[1].q[0], 0.25 * one, 1e-15);
    EXPECT_NEAR(s[2].q[0], 0.5 * one, 1e-15);
    EXPECT_NEAR(s[3].q[0], 0.25 * one, 1e-15);
    EXPECT_EQ(s[4].q[0], 0.0);
    // Through retime_path: smoothed first, the same positions.
    const RetimeResult r = retime_path(p, limits_deg(100, 1000), {.smooth_window = 2});
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r.path[2].q[0], 0.5 * one, 1e-15);
}

TEST(TimedPath, SamplingIsLinearBetweenWaypoints) {
    // 0 -> 10 deg over 0.1 s (100 deg/s), then -> 4 deg over 0.2 s (-30 deg/s); at t = 1.1 s the
    // velocity changes by -130 deg/s over a mean (0.1 + 0.2) / 2 = 0.15 s: -866.67 deg/s².
    const std::vector<TimedWaypoint> p{at(1.0, {0, 1}), at(1.1, {10, 1}), at(1.3, {4, 1})};
    EXPECT_EQ(sample_path(p, 1.0).q, p[0].q);
    EXPECT_EQ(sample_path(p, 1.1).q, p[1].q);
    EXPECT_EQ(sample_path(p, 1.3).q, p[2].q);
    EXPECT_EQ(sample_path(p, 0.0).q, p[0].q);  // before: the first waypoint, still
    EXPECT_EQ(sample_path(p, 9.0).q, p[2].q);  // after: the last
    EXPECT_EQ(sample_path(p, 9.0).v, JointVector::Zero(kJoints));
    const JointState mid = sample_path(p, 1.05);
    EXPECT_NEAR(rad_to_deg(mid.q[0]), 5, 1e-12);
    EXPECT_NEAR(rad_to_deg(mid.q[1]), 1, 1e-12);
    EXPECT_NEAR(rad_to_deg(mid.v[0]), 100, 1e-9);
    EXPECT_NEAR(rad_to_deg(mid.a[0]), 100 / 0.1, 1e-6);  // from rest over the first 0.1 s
    const JointState late = sample_path(p, 1.25);
    EXPECT_NEAR(rad_to_deg(late.q[0]), 10 - 30 * 0.15, 1e-9);
    EXPECT_NEAR(rad_to_deg(late.v[0]), -30, 1e-9);
    EXPECT_NEAR(rad_to_deg(late.a[0]), -130 / 0.15, 1e-6);
    EXPECT_TRUE(sample_path({}, 1).q.size() == 0);
}

TEST(TimedPath, NotAPathIsAnError) {
    const JointLimits l = limits_deg(100, 1000);
    EXPECT_NE(timed_path_error({at(0, {}), at(0, {})}, l).find("waypoint 2's time is not at least"), std::string::npos);
    EXPECT_NE(timed_path_error({at(1, {}), at(0.5, {})}, l), "");
    TimedWaypoint short_one{1, JointVector::Zero(3)};
    EXPECT_NE(timed_path_error({at(0, {}), short_one}, l).find("waypoint 2 has 3 joints, not 5"), std::string::npos);
    EXPECT_NE(timed_path_error({at(std::nan(""), {})}, l), "");
    EXPECT_EQ(timed_path_error({at(0, {}), at(0.01, {})}, l), "");
    EXPECT_EQ(timed_path_error({}, l), "");
    const RetimeResult r = retime_path({at(0, {}), at(0, {})}, l);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(r.path.empty());
    EXPECT_TRUE(retime_path({}, l).ok());
    // One waypoint: nothing to time, kept.
    const RetimeResult one = retime_path({at(7, {3})}, l);
    ASSERT_TRUE(one.ok());
    ASSERT_EQ(one.path.size(), 1u);
    EXPECT_EQ(one.path[0].t, 7.0);
}

}  // namespace
}  // namespace arm
