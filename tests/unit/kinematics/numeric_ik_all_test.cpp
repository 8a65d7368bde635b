// What arm-ik builds on numeric IK (numeric_ik_all.hpp, numeric_ik_limits.hpp), checked by FK and
// by hand: the distinct solutions of a UR5 pose (its eight closed-form branches, Hawkins 2013,
// are the most there can be), each meeting the pose; a target the limits forbid told from one the
// arm cannot meet; and the thesis arms, where numeric IK from a seed near one of the four exact
// pose solutions must come to the closed form's answer (ik.hpp), joint for joint.
#include <gtest/gtest.h>

#include <random>

#include "arm/kinematics/ik.hpp"
#include "arm/kinematics/numeric_ik_all.hpp"
#include "arm/kinematics/numeric_ik_limits.hpp"
#include "ur5_chain.hpp"

namespace arm {
namespace {

ChainVector random_inside(const SerialChain& c, std::mt19937_64& rng) {
    ChainVector q(static_cast<Eigen::Index>(c.joints.size()));
    for (size_t i = 0; i < c.joints.size(); ++i)
        q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(c.joints[i].min, c.joints[i].max)(rng);
    return q;
}

NumericIkOptions counted(int restarts) {
    NumericIkOptions o;
    o.max_restarts = restarts;  // restarts, not milliseconds: the same answers at any load
    o.timeout_ms = 60'000;
    return o;
}

TEST(NumericIkAll, DistinctUr5SolutionsEachMeetThePose) {
    const SerialChain c = test::ur5();
    std::mt19937_64 rng(21);
    int total = 0;
    for (int k = 0; k < 20; ++k) {
        const ChainVector truth = random_inside(c, rng);
        const Eigen::Isometry3d target = chain_fk(c, truth);
        const std::vector<ChainVector> sols = numeric_ik_all(c, target, truth, counted(60));
        ASSERT_FALSE(sols.empty()) << k;
        // The seed is an answer: it comes first (nearest the seed).
        EXPECT_LT((sols[0] - truth).cwiseAbs().maxCoeff(), 1e-3) << k;
        for (size_t i = 0; i < sols.size(); ++i) {
            const Eigen::Isometry3d got = chain_fk(c, sols[i]);
            EXPECT_LE((got.translation() - target.translation()).norm(), 1e-2) << k;
            EXPECT_LE(Eigen::AngleAxisd(got.linear().transpose() * target.linear()).angle(), 1e-4) << k;
            for (size_t j = 0; j < i; ++j)
                EXPECT_GT((sols[i] - sols[j]).cwiseAbs().maxCoeff(), kDistinctJointRad) << k << ": " << i << " = " << j;
            if (i) {
                EXPECT_GE((sols[i] - truth).squaredNorm(), (sols[i - 1] - truth).squaredNorm()) << k;
            }
        }
        // The UR5's joints span ±2π: each of the eight branches has several representatives.
        EXPECT_GE(sols.size(), 2u) << k;
        total += static_cast<int>(sols.size());
    }
    EXPECT_GT(total, 20 * 4);
}

TEST(NumericIkAll, SameSolutionUsesTheStatedTolerances) {
    SerialChain c;
    c.joints.resize(2);
    c.joints[1].type = JointType::prismatic;
    ChainVector a(2), b(2);
    a << 0.5, 10;
    b << 0.5 + 0.9 * kDistinctJointRad, 10 + 0.9 * kDistinctJointMm;
    EXPECT_TRUE(same_solution(c, a, b));
    b[0] = 0.5 + 1.1 * kDistinctJointRad;
    EXPECT_FALSE(same_solution(c, a, b));
    b[0] = 0.5;
    b[1] = 10 + 1.1 * kDistinctJointMm;
    EXPECT_FALSE(same_solution(c, a, b));
}

// A 3-joint arm whose yaw turns ±90 deg only: a point behind it needs yaw 180 deg.
SerialChain yaw_limited_arm() {
    SerialChain c;
    for (const DhRow& row : {DhRow{kPi / 2, 0, 100, 0}, DhRow{0, 200, 0, 0}, DhRow{0, 150, 0, 0}}) {
        ChainJoint j;
        j.dh = row;
        j.min = -kPi / 2;
        j.max = kPi / 2;
        c.joints.push_back(j);
    }
    c.joints[0].name = "yaw";
    return c;
}

TEST(NumericIkLimits, TellsTheLimitsFromTheReach) {
    const SerialChain c = yaw_limited_arm();
    NumericIkOptions o = counted(20);
    o.task = IkTask::position;
    // (-250, 0, 100): the arm folded in its own plane reaches 250 mm (200 + 150 at q3 ≈ 83 deg
    // gives |p| = sqrt(200² + 150² + 2·200·150·cos q3) = 250) only at yaw ±180 deg, shoulder level.
    Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
    behind.translation() = Eigen::Vector3d(-250, 0, 100);
    EXPECT_NE(numeric_ik(c, behind, ChainVector::Zero(3), o).status, NumericIkStatus::ok);
    const LimitVerdict v = numeric_ik_limit_verdict(c, behind, ChainVector::Zero(3), o);
    ASSERT_EQ(v.kind, LimitVerdict::Kind::outside);
    // The shoulder and elbow stay within ±90 deg in front; only the yaw can put the arm behind.
    // (A shoulder tipped back over 90 deg is the other way: the first joint outside is named.)
    EXPECT_TRUE(v.joint == 0 || v.joint == 1) << v.joint;
    if (v.joint == 0) {
        EXPECT_NEAR(std::abs(v.value), kPi, 1e-3);
    }
    EXPECT_LE((chain_fk(chain_without_limits(c), v.q).translation() - behind.translation()).norm(), 1e-2);
    // (0, 380, 100): 380 mm from the shoulder (0, 0, 100), past the 200 + 150 = 350 mm the links
    // reach, though within the 450 mm bound of the reach test: no answer even without the limits.
    Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
    far.translation() = Eigen::Vector3d(0, 380, 100);
    EXPECT_EQ(numeric_ik_limit_verdict(c, far, ChainVector::Zero(3), o).kind, LimitVerdict::Kind::unreachable);
}

// A yaw a whole turn away from its limits' range is no limit: the answer comes back inside.
TEST(NumericIkLimits, AWholeTurnIsTurnedBackIntoTheLimits) {
    SerialChain c = yaw_limited_arm();
    c.joints[0].min = kPi / 2;  // yaw in [90, 270] deg: the wide solve answers in (-180, 180]
    c.joints[0].max = 3 * kPi / 2;
    NumericIkOptions o = counted(20);
    o.task = IkTask::position;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    ChainVector q(3);
    q << deg_to_rad(200), 0.3, 0.5;  // the widened chain's yaw range (-180, 180] has it as -160
    t.translation() = chain_fk(c, q).translation();
    const LimitVerdict v = numeric_ik_limit_verdict(c, t, ChainVector::Zero(3), o);
    ASSERT_EQ(v.kind, LimitVerdict::Kind::inside);
    EXPECT_GE(v.q[0], c.joints[0].min);
    EXPECT_LE(v.q[0], c.joints[0].max);
    EXPECT_LE((chain_fk(c, v.q).translation() - t.translation()).norm(), 1e-2);
}

// The thesis arms: numeric IK on chain_of_model from a seed 3 deg off one of the closed form's
// exact pose solutions comes to that solution, and both answers' FK is the target.
TEST(NumericIkAll, AgreesWithTheClosedFormOnTheThesisArms) {
    for (const char* name : {"ai-arm", "dc-arm"}) {
        const Model m = *builtin_model(name);
        const SerialChain c = chain_of_model(m);
        std::mt19937_64 rng(33);
        // One descent (the seed's basin), to tolerances far below the default ones, so that the
        // joints themselves converge (1e-4 rad near a singularity leaves them 0.2 deg apart).
        NumericIkOptions o = counted(0);
        o.position_tolerance_mm = 1e-8;
        o.orientation_tolerance_rad = 1e-11;
        o.max_iterations = 200;
        int compared = 0;
        for (int k = 0; k < 300; ++k) {
            const ChainVector truth = random_inside(c, rng);
            const Eigen::Isometry3d target = forward_kinematics(m, truth);
            const ChainVector seed = truth + ChainVector::Constant(5, deg_to_rad(3));
            const IkResult closed = ik_pose(m, target, seed);
            if (closed.status != IkStatus::ok || closed.singular) continue;
            const NumericIkResult numeric = numeric_ik(c, target, seed, o);
            ASSERT_EQ(numeric.status, NumericIkStatus::ok) << name << " " << k;
            EXPECT_LT((numeric.q - closed.q).cwiseAbs().maxCoeff(), 1e-6) << name << " " << k;
            for (const ChainVector& q : {ChainVector(closed.q), numeric.q}) {
                const Eigen::Isometry3d got = forward_kinematics(m, q);
                EXPECT_LE((got.translation() - target.translation()).norm(), 1e-2) << name << " " << k;
                EXPECT_LE(Eigen::AngleAxisd(got.linear().transpose() * target.linear()).angle(), 1e-4) << name;
            }
            ++compared;
        }
        EXPECT_GT(compared, 250) << name;
    }
}

}  // namespace
}  // namespace arm
