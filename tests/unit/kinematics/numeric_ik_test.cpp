// Numeric IK (numeric_ik.hpp), checked by the property it must have: FK of the answer meets the
// target within the tolerance and the answer is inside the limits, on random reachable targets
// (the FK of random joint values within the limits): UR5's full pose from the zero seed, the
// thesis arms' position and approach axis, a 3-joint arm's position. Success rates are counted,
// not timed (timing is bench/ work).
#include "arm/kinematics/numeric_ik.hpp"

#include <gtest/gtest.h>

#include <random>

#include "ur5_chain.hpp"

namespace arm {
namespace {

using test::ur5;

ChainVector random_inside(const SerialChain& c, std::mt19937_64& rng) {
    ChainVector q(static_cast<Eigen::Index>(c.joints.size()));
    for (size_t i = 0; i < c.joints.size(); ++i) {
        std::uniform_real_distribution<double> u(c.joints[i].min, c.joints[i].max);
        q[static_cast<Eigen::Index>(i)] = u(rng);
    }
    return q;
}

bool inside(const SerialChain& c, const ChainVector& q) {
    for (size_t i = 0; i < c.joints.size(); ++i) {
        const double v = q[static_cast<Eigen::Index>(i)];
        if (!(v >= c.joints[i].min && v <= c.joints[i].max)) return false;
    }
    return true;
}

// Independent of the solver's own error terms: the angle between the frames, and between the
// z axes.
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return Eigen::AngleAxisd(a.transpose() * b).angle();
}
double axis_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

struct Tally {
    int ok = 0, total = 0;
};

Tally solve_random_targets(const SerialChain& c, int count, const NumericIkOptions& o, uint64_t seed) {
    std::mt19937_64 rng(seed);
    Tally t;
    const ChainVector zero = ChainVector::Zero(static_cast<Eigen::Index>(c.joints.size()));
    for (int k = 0; k < count; ++k) {
        const Eigen::Isometry3d target = chain_fk(c, random_inside(c, rng));
        const NumericIkResult r = numeric_ik(c, target, zero, o);
        ++t.total;
        EXPECT_TRUE(inside(c, r.q)) << k;
        if (r.status != NumericIkStatus::ok) continue;
        const Eigen::Isometry3d got = chain_fk(c, r.q);
        EXPECT_LE((got.translation() - target.translation()).norm(), o.position_tolerance_mm) << k;
        if (o.task == IkTask::pose) {
            EXPECT_LE(rotation_angle(got.linear(), target.linear()), o.orientation_tolerance_rad * 1.0001) << k;
        }
        if (o.task == IkTask::position_approach) {
            EXPECT_LE(axis_angle(got.linear().col(2), target.linear().col(2)), o.orientation_tolerance_rad * 1.0001) << k;
        }
        ++t.ok;
    }
    return t;
}

TEST(NumericIk, Ur5FullPoseOn10000RandomTargetsFromZero) {
    NumericIkOptions o;     // 1e-5 m, 1e-4 rad
    o.max_restarts = 200;   // a budget in restarts, not time: the count is the same under any
    o.timeout_ms = 60'000;  // load or sanitizer (this counts successes, it does not time them)
    const Tally t = solve_random_targets(ur5(), 10000, o, 5);
    EXPECT_GE(t.ok, 9990) << t.ok << " of " << t.total;  // >= 99.9 %
}

TEST(NumericIk, ThesisArmsPositionAndApproach) {
    NumericIkOptions o;
    o.task = IkTask::position_approach;
    o.max_restarts = 200;  // as above: restarts, not milliseconds
    o.timeout_ms = 60'000;
    for (const char* name : {"ai-arm", "dc-arm"}) {
        const Tally t = solve_random_targets(chain_of_model(*builtin_model(name)), 2000, o, 9);
        EXPECT_GE(t.ok, 1998) << name << ": " << t.ok << " of " << t.total;
    }
}

// The OpenManipulator-X's four joints: its approach axis lies in the vertical plane through its
// base axis, so FK targets ask a position and a pitch of it, which its joints 2-4 can meet.
TEST(NumericIk, OpenManipulatorXPositionAndApproach) {
    NumericIkOptions o;
    o.task = IkTask::position_approach;
    o.max_restarts = 200;  // restarts, not milliseconds
    o.timeout_ms = 60'000;
    const Tally t = solve_random_targets(chain_of_model(*builtin_model("openmanipulator-x")), 2000, o, 9);
    EXPECT_GE(t.ok, 1998) << t.ok << " of " << t.total;
}

TEST(NumericIk, PositionOnlyOfAThreeJointArm) {
    SerialChain c;
    for (const DhRow& row : {DhRow{kPi / 2, 0, 100, 0}, DhRow{0, 200, 0, 0}, DhRow{0, 150, 0, 0}}) {
        ChainJoint j;
        j.dh = row;
        j.min = -kPi;
        j.max = kPi;
        c.joints.push_back(j);
    }
    NumericIkOptions o;
    o.task = IkTask::position;
    o.timeout_ms = 50;
    const Tally t = solve_random_targets(c, 2000, o, 3);
    EXPECT_GE(t.ok, 1998) << t.ok;
}

TEST(NumericIk, SaysWhyItFails) {
    const SerialChain c = ur5();
    Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
    far.translation() = Eigen::Vector3d(3000, 0, 0);
    const NumericIkResult r = numeric_ik(c, far, ChainVector::Zero(6));
    EXPECT_EQ(r.status, NumericIkStatus::out_of_reach);
    EXPECT_NE(r.message.find("3000.0 mm from the base"), std::string::npos) << r.message;
    // Within reach of the bound but not of the arm (inside its base column): no convergence,
    // with the best distance and the answer still inside the limits.
    SerialChain limited = ur5();
    for (auto& j : limited.joints) {
        j.min = -0.1;
        j.max = 0.1;
    }
    Eigen::Isometry3d behind = chain_fk(ur5(), ChainVector::Constant(6, 2.0));
    NumericIkOptions o;
    o.timeout_ms = 2;
    const NumericIkResult n = numeric_ik(limited, behind, ChainVector::Zero(6), o);
    EXPECT_EQ(n.status, NumericIkStatus::no_convergence);
    EXPECT_TRUE(inside(limited, n.q));
    EXPECT_GT(n.restarts, 0);
    EXPECT_NE(n.message.find("mm and"), std::string::npos) << n.message;
}

// A chain longer than kMaxChainJoints (8), or a seed of another length, is a caller's bug: refused
// before the solver's fixed arrays of 8 are filled from it.
TEST(NumericIk, RefusesChainsItCannotHold) {
    SerialChain nine = ur5();
    while (nine.joints.size() < 9) nine.joints.push_back(nine.joints.back());
    EXPECT_THROW(numeric_ik(nine, Eigen::Isometry3d::Identity(), ChainVector::Zero(8)), std::invalid_argument);
    EXPECT_THROW(numeric_ik(ur5(), Eigen::Isometry3d::Identity(), ChainVector::Zero(5)), std::invalid_argument);
}

TEST(NumericIk, TheSeedIsKeptWhenItIsAnAnswer) {
    const SerialChain c = ur5();
    ChainVector q(6);
    q << 0.4, -1.2, 1.1, -0.5, 0.8, -0.3;
    const NumericIkResult r = numeric_ik(c, chain_fk(c, q), q);
    ASSERT_EQ(r.status, NumericIkStatus::ok);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ((r.q - q).norm(), 0);
}

}  // namespace
}  // namespace arm
