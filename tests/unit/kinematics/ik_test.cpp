// Inverse kinematics against independent references: the thesis's Table 5.2 pose and its four
// exact solutions (docs/thesis-errata.md), forward kinematics round trips on 100,000 random
// configurations, and a brute-force scan of the redundant family written differently from the
// solver (it walks θ1 and θ2 grids and solves the rest directly; the solver walks the swivel).
#include "arm/kinematics/ik.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "arm/kinematics/fk.hpp"
#include "arm/model/model.hpp"
#include "joint_degrees.hpp"

namespace arm {
namespace {

using test::deg;

double wrap(double x) {
    x = std::remainder(x, 2 * kPi);
    return x <= -kPi ? x + 2 * kPi : x;
}

// Largest joint difference modulo 2π [rad].
double joint_gap(const JointVector& a, const JointVector& b) {
    double g = 0;
    for (int i = 0; i < kThesisJointCount; ++i) g = std::max(g, std::abs(wrap(a[i] - b[i])));
    return g;
}

// Angle of the rotation taking R1 to R2 [rad].
double rotation_gap(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) {
    return Eigen::AngleAxisd(R1.transpose() * R2).angle();
}

JointVector random_inside(const Model& m, std::mt19937_64& rng) {
    JointVector q(kThesisJointCount);
    for (int i = 0; i < kThesisJointCount; ++i)
        q[i] = std::uniform_real_distribution<double>(m.joints[i].min, m.joints[i].max)(rng);
    return q;
}

Model model(const char* name) { return *builtin_model(name); }

// A user model with θ offsets and lopsided limits, to check that the solver honours both.
Model offset_model() {
    Model m = model("dc-arm");
    const double off[] = {30, -20, 45, 10, -60}, lo[] = {-120, -170, -200, -160, -100},
                 hi[] = {150, 100, 90, 170, 200};
    for (int i = 0; i < kThesisJointCount; ++i) {
        m.joints[i].dh.theta_offset = deg_to_rad(off[i]);
        m.joints[i].min = deg_to_rad(lo[i]);
        m.joints[i].max = deg_to_rad(hi[i]);
    }
    return m;
}

TEST(IkPose, Table52HasExactlyTheFourSolutionsOfTheNotes) {
    const Model m = model("dc-arm");
    const JointVector q = deg(40, 80, -110, -110, -30);
    const auto T = forward_kinematics(m, q);
    std::array<JointVector, 4> sols;
    ASSERT_EQ(ik_pose_all(m, T, JointVector::Zero(kThesisJointCount), sols), 4);
    // docs/thesis-errata.md: corrected, the IK gives the pose of Table 5.2 exactly four solutions.
    const std::vector<JointVector> want = {deg(40, 80, -110, -110, -30), deg(40, 80, 70, 110, 150),
                                           deg(-140, -80, -110, 110, 150),
                                           deg(-140, -80, 70, -110, -30)};
    for (const auto& w : want) {
        int found = 0;
        for (const auto& s : sols) found += joint_gap(s, w) < 1e-9;
        EXPECT_EQ(found, 1) << "solution " << w.transpose() * (180 / kPi) << " not found once";
    }
    // ik_pose picks the one nearest the seed.
    IkResult r = ik_pose(m, T, deg(35, 85, -100, -100, -20));
    ASSERT_EQ(r.status, IkStatus::ok);
    EXPECT_LT(joint_gap(r.q, q), 1e-9);
    r = ik_pose(m, T, deg(-130, -70, 60, -100, -20));
    ASSERT_EQ(r.status, IkStatus::ok);
    EXPECT_LT(joint_gap(r.q, deg(-140, -80, 70, -110, -30)), 1e-9);
}

TEST(IkPose, ZeroPosesGiveTheZeroConfiguration) {
    // Thesis 3.4: (0, 0, 730) and (0, 0, 740) with the zero orientation give all joints 0.
    for (const char* name : {"ai-arm", "dc-arm"}) {
        const Model m = model(name);
        const auto T = forward_kinematics(m, JointVector::Zero(kThesisJointCount));
        IkResult r = ik_pose(m, T, JointVector::Zero(kThesisJointCount));
        ASSERT_EQ(r.status, IkStatus::ok) << name;
        EXPECT_LT(r.q.cwiseAbs().maxCoeff(), 1e-12) << name;
        EXPECT_TRUE(r.singular);
        const IkResult p = ik_position(m, T.translation(), JointVector::Zero(kThesisJointCount));
        ASSERT_EQ(p.status, IkStatus::ok) << name;
        EXPECT_LT(p.q.cwiseAbs().maxCoeff(), 1e-12) << name;
    }
}

void expect_pose_round_trip(const Model& m, const JointVector& q, const JointVector& seed,
                            double& worst_mm, double& worst_rad) {
    const auto T = forward_kinematics(m, q);
    const IkResult r = ik_pose(m, T, seed);
    ASSERT_EQ(r.status, IkStatus::ok) << q.transpose();
    ASSERT_FALSE(first_joint_outside_limits(m, r.q)) << r.q.transpose();
    const auto T2 = forward_kinematics(m, r.q);
    worst_mm = std::max(worst_mm, (T2.translation() - T.translation()).norm());
    worst_rad = std::max(worst_rad, rotation_gap(T.linear(), T2.linear()));
    // Every one of the (up to four) solutions is exact too.
    std::array<JointVector, 4> sols;
    const int n = ik_pose_all(m, T, seed, sols);
    for (int k = 0; k < n; ++k) {
        const auto Tk = forward_kinematics(m, sols[k]);
        worst_mm = std::max(worst_mm, (Tk.translation() - T.translation()).norm());
        worst_rad = std::max(worst_rad, rotation_gap(T.linear(), Tk.linear()));
    }
}

TEST(IkPose, RoundTrip100kRandomConfigurations) {
    std::mt19937_64 rng(20110701);
    double worst_mm = 0, worst_rad = 0;
    const Model models[] = {model("ai-arm"), model("dc-arm"), offset_model()};
    for (int k = 0; k < 100000; ++k) {
        const Model& m = models[k % 3];
        expect_pose_round_trip(m, random_inside(m, rng), random_inside(m, rng), worst_mm, worst_rad);
        if (HasFatalFailure()) return;
    }
    EXPECT_LT(worst_mm, 1e-9);
    EXPECT_LT(worst_rad, 1e-9);
    RecordProperty("worst_mm", std::to_string(worst_mm));
}

TEST(IkPose, SingularConfigurationsShareTheFreeTurnNearestTheSeed) {
    const Model m = model("dc-arm");
    double worst_mm = 0, worst_rad = 0;
    const JointVector seed = deg(10, 20, 30, 40, 50);
    // s2 = 0 (joints 1 and 3 aligned), s4 = 0 (3 and 5 aligned), both, and θ2 = 180.
    for (const JointVector& q : {deg(25, 0, -40, 60, 10), deg(25, 70, -40, 0, 10),
                                 deg(25, 0, -40, 0, 10), deg(-60, 0, 0, 90, 0)}) {
        expect_pose_round_trip(m, q, seed, worst_mm, worst_rad);
        const IkResult r = ik_pose(m, forward_kinematics(m, q), seed);
        EXPECT_TRUE(r.singular);
        ASSERT_TRUE(r.q.allFinite());
        // The documented rule: of the aligned pair only θ1 + θ3 (s2 = 0, θ2 = 0) or θ3 + θ5
        // (s4 = 0, θ4 = 0) is fixed; the pair nearest the seed shares the correction equally.
        if (q[1] == 0 && q[3] != 0) {
            EXPECT_NEAR(wrap(r.q[0] + r.q[2] - q[0] - q[2]), 0, 1e-9);
            EXPECT_NEAR(r.q[0] - seed[0], r.q[2] - seed[2], 1e-9);
        }
        if (q[3] == 0 && q[1] != 0) {
            EXPECT_NEAR(wrap(r.q[2] + r.q[4] - q[2] - q[4]), 0, 1e-9);
            EXPECT_NEAR(r.q[2] - seed[2], r.q[4] - seed[4], 1e-9);
        }
        if (q[1] == 0 && q[3] == 0) {
            EXPECT_NEAR(r.q[0], seed[0], 1e-12);
        }
    }
    EXPECT_LT(worst_mm, 1e-9);
    EXPECT_LT(worst_rad, 1e-9);
}

// Singular poses (s2 = 0 or s4 = 0) of configurations with q5 on a limit, one of them exactly
// 180 deg (q5 in [-90, 180] with a -60 deg offset): an answer inside the limits exists (the
// configuration the pose came from), so ik_pose must give one. The singular rule clamps the
// aligned pair onto a limit and recomputes the other joints from the pose; with the limit slack
// applied there as well as in the test of the result, values landed beyond the tolerance and the
// pose was refused (2 of these 20,000 before the fix). One tolerance, applied once, when a value
// is tested (docs/kinematics.md, Tolerances).
TEST(IkPose, ASingularPoseAtA180DegreeLimitIsAnswered) {
    Model m = model("dc-arm");
    m.joints[4].dh.theta_offset = deg_to_rad(-60);
    m.joints[4].min = deg_to_rad(-90);
    m.joints[4].max = deg_to_rad(180);
    std::mt19937_64 rng(11);
    int checked = 0, failed = 0;
    for (int n = 0; n < 20000; ++n) {
        JointVector q = random_inside(m, rng), seed = random_inside(m, rng);
        const int kind = n % 4;
        if (kind & 1) q[1] = 0; else q[3] = 0;
        q[4] = (kind & 2) ? m.joints[4].max : m.joints[4].min;
        const Eigen::Isometry3d T = forward_kinematics(m, q);
        const IkResult r = ik_pose(m, T, seed);
        ++checked;
        if (r.status != IkStatus::ok || first_joint_outside_limits(m, r.q)) {
            if (failed++ < 5)
                ADD_FAILURE() << "q " << (q * 180 / kPi).transpose() << " seed "
                              << (seed * 180 / kPi).transpose() << ": " << r.message;
        }
    }
    EXPECT_EQ(failed, 0) << " of " << checked;
}

TEST(IkPose, InconsistentPoseIsOutOfReach) {
    const Model m = model("dc-arm");
    Eigen::Isometry3d T = forward_kinematics(m, deg(40, 80, -110, -110, -30));
    T.translation() += Eigen::Vector3d(5, 0, 0);
    std::array<JointVector, 4> sols;
    EXPECT_EQ(ik_pose_all(m, T, JointVector::Zero(kThesisJointCount), sols), 0);
    const IkResult r = ik_pose(m, T, JointVector::Zero(kThesisJointCount));
    EXPECT_EQ(r.status, IkStatus::out_of_reach);
    EXPECT_NE(r.message.find("out of reach"), std::string::npos) << r.message;
}

TEST(IkPose, ReachableOnlyOutsideTheLimits) {
    Model m = model("dc-arm");
    const auto T = forward_kinematics(m, deg(40, 80, -110, -110, -30));
    // Shoulder limited to 0..60: all four solutions have θ2 = ±80.
    m.joints[1].min = 0;
    m.joints[1].max = deg_to_rad(60);
    const IkResult r = ik_pose(m, T, JointVector::Zero(kThesisJointCount));
    EXPECT_EQ(r.status, IkStatus::outside_limits);
    EXPECT_NE(r.message.find("outside the joint limits"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("joint 2"), std::string::npos) << r.message;
}

TEST(IkPosition, UnreachablePointMessage) {
    const IkResult r = ik_position(model("ai-arm"), {900, 0, 0}, JointVector::Zero(kThesisJointCount));
    EXPECT_EQ(r.status, IkStatus::out_of_reach);
    EXPECT_EQ(r.message,
              "(900, 0, 0) is out of reach: 900.0 mm from the shoulder, the arm reaches 90.0 to "
              "730.0 mm");
    const IkResult n = ik_position(model("dc-arm"), {10, 20, 0}, JointVector::Zero(kThesisJointCount));
    EXPECT_EQ(n.status, IkStatus::out_of_reach);
    EXPECT_NE(n.message.find("reaches 60.0 to 740.0 mm"), std::string::npos) << n.message;
}

TEST(IkPosition, ReachableOnlyOutsideTheLimits) {
    // 95 mm from the shoulder needs an elbow bend of 176.6 deg; the ai-arm's elbow stops at 149.
    const Model m = model("ai-arm");
    const IkResult r = ik_position(m, {0, 95, 0}, JointVector::Zero(kThesisJointCount));
    EXPECT_EQ(r.status, IkStatus::outside_limits);
    EXPECT_NE(r.message.find("joint 4 (elbow)"), std::string::npos) << r.message;
}

// ---- the independent brute-force scan of the family -------------------------------------

struct Scan {
    double best = INFINITY;
    JointVector q = JointVector::Zero(kThesisJointCount);
};

// Offers the configuration with θ1, θ2 (DH angles) given: the elbow is then fixed, θ4 has two
// signs and θ3 follows from the forearm's direction in frame 2. Kept only if FK confirms it.
void offer(const Model& m, const Eigen::Vector3d& p, double t1, double t2, const JointVector& seed,
           double q5, Scan& scan) {
    const double d3 = m.joints[2].dh.d, d5 = m.joints[4].dh.d;
    const Eigen::Matrix3d R02 = (Eigen::AngleAxisd(t1, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(t2, Eigen::Vector3d::UnitY()))
                                    .toRotationMatrix();
    const Eigen::Vector3d f = R02.transpose() * (p - d3 * R02.col(2)) / d5;  // forearm, frame 2
    for (int sgn : {1, -1}) {
        const double t4 = std::atan2(sgn * std::hypot(f.x(), f.y()), f.z());
        const double t3 = std::atan2(sgn * f.y(), sgn * f.x());
        JointVector q(kThesisJointCount);
        const double th[] = {t1, t2, t3, t4};
        bool inside = true;
        for (int i = 0; i < 4; ++i) {
            // Of θ - offset + 360k inside the limits, the one nearest the seed.
            double best = INFINITY;
            for (int turns = -2; turns <= 2; ++turns) {
                const double v = th[i] - m.joints[i].dh.theta_offset + 2 * kPi * turns;
                if (v < m.joints[i].min || v > m.joints[i].max) continue;
                if (std::abs(v - seed[i]) < best) best = std::abs(v - seed[i]), q[i] = v;
            }
            inside = inside && best < INFINITY;
        }
        q[4] = q5;
        if (!inside) continue;
        if ((fk_position(m, q) - p).norm() > 1e-6) continue;
        const double d = (q - seed).squaredNorm();
        if (d < scan.best) scan.best = d, scan.q = q;
    }
}

// Walks θ1 over a grid (solving θ2 from |elbow - p| = d5) and θ2 over a grid (solving θ1).
Scan brute_force(const Model& m, const Eigen::Vector3d& p, const JointVector& seed, int steps) {
    Scan scan;
    const double d3 = m.joints[2].dh.d, d5 = m.joints[4].dh.d;
    // The elbow e = d3 (c1 s2, s1 s2, c2) must satisfy e·p = (d3² + |p|² - d5²) / 2.
    const double k = (d3 * d3 + p.squaredNorm() - d5 * d5) / (2 * d3);
    const double q5 = std::clamp(seed[4], m.joints[4].min, m.joints[4].max);
    for (int i = 0; i < steps; ++i) {
        const double t = -kPi + 2 * kPi * (i + 0.5) / steps;
        // Grid in θ1: s2 (c1 px + s1 py) + c2 pz = k.
        {
            const double A = std::cos(t) * p.x() + std::sin(t) * p.y(), B = p.z();
            const double R = std::hypot(A, B);
            if (R > 0 && std::abs(k / R) <= 1) {
                const double base = std::atan2(A, B), d = std::acos(k / R);
                for (double t2 : {base + d, base - d}) offer(m, p, t, t2, seed, q5, scan);
            }
        }
        // Grid in θ2: s2 (c1 px + s1 py) = k - c2 pz.
        {
            const double A = std::sin(t) * p.x(), B = std::sin(t) * p.y(), C = k - std::cos(t) * p.z();
            const double R = std::hypot(A, B);
            if (R > 0 && std::abs(C / R) <= 1) {
                const double base = std::atan2(B, A), d = std::acos(C / R);
                for (double t1 : {base + d, base - d}) offer(m, p, t1, t, seed, q5, scan);
            }
        }
    }
    return scan;
}

// The check of every scan test: when the scan finds members of the family for `p` (`scanned`),
// none is nearer `seed` than the solver's `answer`. Call under ASSERT_NO_FATAL_FAILURE.
void expect_no_nearer_scanned(const Model& m, const Eigen::Vector3d& p, const JointVector& seed,
                              const JointVector& answer, bool& scanned) {
    const Scan scan = brute_force(m, p, seed, 3000);
    scanned = scan.best < INFINITY;
    if (!scanned) return;
    ASSERT_LE((answer - seed).squaredNorm(), scan.best + 1e-10)
        << m.name << " point " << p.transpose() << "\nseed " << seed.transpose() << "\nsolver "
        << answer.transpose() << "\nscan " << scan.q.transpose();
}

TEST(IkPosition, RoundTrip100kRandomConfigurations) {
    std::mt19937_64 rng(7);
    double worst = 0;
    const Model models[] = {model("ai-arm"), model("dc-arm"), offset_model()};
    for (int k = 0; k < 100000; ++k) {
        const Model& m = models[k % 3];
        const JointVector q = random_inside(m, rng);
        const Eigen::Vector3d p = fk_position(m, q);
        // Seeds: random, the zero pose, and a near one (a stream's previous answer).
        const JointVector seed = k % 5 == 0   ? JointVector::Zero(kThesisJointCount)
                                 : k % 5 == 1 ? JointVector(q + JointVector::Constant(kThesisJointCount, 0.05))
                                              : random_inside(m, rng);
        const IkResult r = ik_position(m, p, seed);
        ASSERT_EQ(r.status, IkStatus::ok) << "q " << q.transpose() << " seed " << seed.transpose();
        ASSERT_TRUE(r.q.allFinite());
        ASSERT_FALSE(first_joint_outside_limits(m, r.q)) << r.q.transpose();
        worst = std::max(worst, (fk_position(m, r.q) - p).norm());
        // The answer is never farther from the seed than the configuration that made the point.
        JointVector qq = q;
        qq[4] = std::clamp(seed[4], m.joints[4].min, m.joints[4].max);
        ASSERT_LE((r.q - seed).squaredNorm(), (qq - seed).squaredNorm() + 1e-12)
            << m.name << " q " << q.transpose() << " seed " << seed.transpose() << " answer "
            << r.q.transpose();
    }
    EXPECT_LT(worst, 1e-6);
}

// Solves `p` from `seed` and holds the answer to FK(IK(p)) = p (1e-6 mm) and to the scan; counts
// in `compared` the targets the scan found members for. Call under ASSERT_NO_FATAL_FAILURE.
void solve_and_expect_no_nearer_scanned(const Model& m, const Eigen::Vector3d& p, const JointVector& seed,
                                        int& compared) {
    const IkResult r = ik_position(m, p, seed);
    ASSERT_EQ(r.status, IkStatus::ok);
    EXPECT_LT((fk_position(m, r.q) - p).norm(), 1e-6);
    bool scanned = false;
    ASSERT_NO_FATAL_FAILURE(expect_no_nearer_scanned(m, p, seed, r.q, scanned));
    compared += scanned;
}

TEST(IkPosition, NoScannedSolutionIsNearerTheSeed) {
    std::mt19937_64 rng(42);
    const Model models[] = {model("ai-arm"), model("dc-arm"), offset_model()};
    int compared = 0;
    for (int k = 0; k < 1500; ++k) {
        const Model& m = models[k % 3];
        const Eigen::Vector3d p = fk_position(m, random_inside(m, rng));
        const JointVector seed = k % 4 == 0 ? JointVector::Zero(kThesisJointCount) : random_inside(m, rng);
        const IkResult r = ik_position(m, p, seed);
        ASSERT_EQ(r.status, IkStatus::ok);
        bool scanned = false;
        ASSERT_NO_FATAL_FAILURE(expect_no_nearer_scanned(m, p, seed, r.q, scanned));
        compared += scanned;
    }
    EXPECT_GT(compared, 1400);
}

// Seeds near an answer, as in a stream, where the solver searches only the swivels at which
// every joint stays within the seed member's distance (its windows): the scan still finds
// nothing nearer. Scales from 1e-4 to 0.3 rad, and configurations with a joint near a limit, so
// that limit crossings fall inside the windows.
TEST(IkPosition, NearSeedsNoScannedSolutionIsNearer) {
    std::mt19937_64 rng(314);
    const Model models[] = {model("ai-arm"), model("dc-arm"), offset_model()};
    const double scales[] = {1e-4, 1e-3, 0.01, 0.05, 0.3};
    int compared = 0;
    for (int k = 0; k < 1500; ++k) {
        const Model& m = models[k % 3];
        JointVector q = random_inside(m, rng);
        if (k % 2) {
            const int i = (k / 2) % 3;  // joint 1, 2 or 3 just inside a limit
            const double in = std::uniform_real_distribution<double>(0, 0.05)(rng);
            q[i] = (k / 6) % 2 ? m.joints[i].max - in : m.joints[i].min + in;
        }
        const double scale = scales[k % 5];
        JointVector seed = q;
        for (int i = 0; i < kThesisJointCount; ++i)
            seed[i] += std::uniform_real_distribution<double>(-scale, scale)(rng);
        const Eigen::Vector3d p = fk_position(m, q);
        ASSERT_NO_FATAL_FAILURE(solve_and_expect_no_nearer_scanned(m, p, seed, compared));
    }
    EXPECT_GT(compared, 1400);
}

// A stream (each seed the previous answer) along a closed path, every 7th answer checked
// against the scan.
TEST(IkPosition, StreamNoScannedSolutionIsNearer) {
    const Model m = model("dc-arm");
    JointVector seed = JointVector::Zero(kThesisJointCount);
    int compared = 0;
    for (int k = 0; k < 2100; ++k) {
        const double t = 2 * kPi * k / 700.0;
        const Eigen::Vector3d p(350 * std::cos(t), 250 * std::sin(2 * t) + 100,
                                150 * std::sin(3 * t));
        const IkResult r = ik_position(m, p, seed);
        ASSERT_EQ(r.status, IkStatus::ok) << p.transpose();
        if (k % 7 == 0) {
            bool scanned = false;
            ASSERT_NO_FATAL_FAILURE(expect_no_nearer_scanned(m, p, seed, r.q, scanned));
            ASSERT_TRUE(scanned) << p.transpose();
            ++compared;
        }
        seed = r.q;
    }
    EXPECT_EQ(compared, 300);
}

// Near the pole (the upper arm within 1 deg of the base axis, |θ2| < 1 deg) θ1 swings through up
// to 180 deg in a small swivel range, and the distance can have two minima close together: the
// case where a search that assumed one minimum per 0.15 rad part missed the nearest member (about
// 1 point in 500). Targets made with |θ2| < 1 deg, seeds near the pole too or anywhere.
TEST(IkPosition, NearPoleNoScannedSolutionIsNearer) {
    std::mt19937_64 rng(2718);
    const Model models[] = {model("ai-arm"), model("dc-arm"), offset_model()};
    std::uniform_real_distribution<double> near_axis(-deg_to_rad(1), deg_to_rad(1));
    // A configuration inside the limits with θ2 = q2 + offset2 within 1 deg of 0.
    auto near_pole = [&](const Model& m) {
        JointVector q = random_inside(m, rng);
        q[1] = std::clamp(near_axis(rng) - m.joints[1].dh.theta_offset, m.joints[1].min, m.joints[1].max);
        return q;
    };
    int compared = 0;
    for (int k = 0; k < 1500; ++k) {
        const Model& m = models[k % 3];
        const JointVector q = near_pole(m);
        const JointVector seed = k % 2 ? near_pole(m) : random_inside(m, rng);
        const Eigen::Vector3d p = fk_position(m, q);
        ASSERT_NO_FATAL_FAILURE(solve_and_expect_no_nearer_scanned(m, p, seed, compared));
    }
    EXPECT_GT(compared, 1400);
}

// The case of issue 12: the member at swivel 0.6375 deg, (105.285, -0.297, 120.625, -52.099,
// -173.008) deg, is inside the dc-arm's limits at D = 4.2899 rad² from the seed (hand-worked from
// those printed angles); the solver answered a member at D = 4.343.
TEST(IkPosition, NearPoleIssueCaseFindsTheNearerMember) {
    const Model m = model("dc-arm");
    const JointVector seed = deg(148.442633, 23.534024, 164.586335, -150.687869, -173.008276);
    const Eigen::Vector3d p(187.500405, 189.652609, 609.559954);
    const IkResult r = ik_position(m, p, seed);
    ASSERT_EQ(r.status, IkStatus::ok);
    EXPECT_LT((fk_position(m, r.q) - p).norm(), 1e-6);
    EXPECT_LT((r.q - seed).squaredNorm(), 4.2899 + 1e-3) << r.q.transpose() * (180 / kPi);
    const Scan scan = brute_force(m, p, seed, 3000);
    EXPECT_LE((r.q - seed).squaredNorm(), scan.best + 1e-10) << scan.q.transpose() * (180 / kPi);
}

TEST(IkPosition, SingularTargetsGiveValidAnswers) {
    const Model m = model("ai-arm");
    const JointVector seed = deg(10, 20, 30, 40, 50);
    // On the base axis, straight up (straight arm), straight down, folded, through the pole.
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(0, 0, 500), Eigen::Vector3d(0, 0, 730), Eigen::Vector3d(0, 0, -400),
          Eigen::Vector3d(0, 90, 0), fk_position(m, deg(0, 0, 0, 90, 0)),
          fk_position(m, deg(30, 0, 20, 50, 0))}) {
        for (const JointVector& s : {seed, JointVector(JointVector::Zero(kThesisJointCount))}) {
            const IkResult r = ik_position(m, p, s);
            if (r.status != IkStatus::ok) {
                EXPECT_EQ(r.status, IkStatus::outside_limits) << p.transpose();
                continue;
            }
            ASSERT_TRUE(r.q.allFinite()) << p.transpose();
            EXPECT_LT((fk_position(m, r.q) - p).norm(), 1e-6) << p.transpose();
            const Scan scan = brute_force(m, p, s, 3000);
            EXPECT_LE((r.q - s).squaredNorm(), scan.best + 1e-10) << p.transpose();
        }
    }
}

TEST(IkPosition, SwivelAndRollArePinned) {
    const Model m = model("dc-arm");
    const Eigen::Vector3d p(200, 300, 100);
    for (double sw : {-170.0, -90.0, 0.0, 45.0, 135.0}) {
        PositionIkOptions o;
        o.swivel = deg_to_rad(sw);
        o.roll = deg_to_rad(25);
        const IkResult r = ik_position(m, p, JointVector::Zero(kThesisJointCount), o);
        ASSERT_EQ(r.status, IkStatus::ok) << sw;
        EXPECT_NEAR(wrap(r.swivel - *o.swivel), 0, 1e-9);
        EXPECT_NEAR(r.q[4], deg_to_rad(25), 1e-12);
        EXPECT_LT((fk_position(m, r.q) - p).norm(), 1e-6);
    }
    // Swivel 0: the elbow is as high as it can be.
    PositionIkOptions o;
    o.swivel = 0.0;
    const IkResult top = ik_position(m, p, JointVector::Zero(kThesisJointCount), o);
    const double z_top = frame_origins(m, top.q)[3].z();
    for (int k = 1; k < 36; ++k) {
        o.swivel = deg_to_rad(10.0 * k);
        const IkResult r = ik_position(m, p, JointVector::Zero(kThesisJointCount), o);
        if (r.status == IkStatus::ok) {
            EXPECT_LE(frame_origins(m, r.q)[3].z(), z_top + 1e-9);
        }
    }
}

TEST(IkPosition, SeedsTheta5Kept) {
    const Model m = model("ai-arm");
    const JointVector seed = deg(0, 30, 0, 60, 77);
    const IkResult r = ik_position(m, {100, 200, 300}, seed);
    ASSERT_EQ(r.status, IkStatus::ok);
    EXPECT_DOUBLE_EQ(r.q[4], seed[4]);
}

TEST(IkApproach, ExactApproachIsReproduced) {
    std::mt19937_64 rng(99);
    const Model m = model("dc-arm");
    for (int k = 0; k < 2000; ++k) {
        const JointVector q = random_inside(m, rng);
        const auto T = forward_kinematics(m, q);
        const Eigen::Vector3d a = T.linear().col(2) * 3.0;  // need not be unit
        const IkResult r = ik_approach(m, T.translation(), a, JointVector::Zero(kThesisJointCount));
        ASSERT_EQ(r.status, IkStatus::ok);
        EXPECT_LT((fk_position(m, r.q) - T.translation()).norm(), 1e-6);
        EXPECT_LT(r.approach_error, 1e-6) << q.transpose();
        const Eigen::Vector3d a2 = forward_kinematics(m, r.q).linear().col(2);
        EXPECT_NEAR(std::acos(std::clamp(a2.dot(a.normalized()), -1.0, 1.0)), r.approach_error, 1e-9);
    }
}

TEST(IkApproach, UnreachableApproachReportsTheAngleLeft) {
    const Model m = model("dc-arm");
    const Eigen::Vector3d p(300, 200, 100), w(0, 0, 1);
    const IkResult r = ik_approach(m, p, w, JointVector::Zero(kThesisJointCount));
    ASSERT_EQ(r.status, IkStatus::ok);
    const Eigen::Vector3d a = forward_kinematics(m, r.q).linear().col(2);
    EXPECT_NEAR(std::acos(a.dot(w)), r.approach_error, 1e-9);
    // No member of the family (scanned by swivel) comes closer.
    PositionIkOptions o;
    for (int k = 0; k < 3600; ++k) {
        o.swivel = deg_to_rad(0.1 * k);
        for (const JointVector& s : {JointVector(JointVector::Zero(kThesisJointCount))}) {
            const IkResult x = ik_position(m, p, s, o);
            if (x.status != IkStatus::ok) continue;
            const Eigen::Vector3d ax = forward_kinematics(m, x.q).linear().col(2);
            EXPECT_GE(std::acos(std::clamp(ax.dot(w), -1.0, 1.0)), r.approach_error - 1e-9);
        }
    }
}

TEST(IkApproach, ZeroApproachRejected) {
    const IkResult r = ik_approach(model("dc-arm"), {300, 200, 100}, {0, 0, 0}, JointVector::Zero(kThesisJointCount));
    EXPECT_NE(r.status, IkStatus::ok);
}

}  // namespace
}  // namespace arm
