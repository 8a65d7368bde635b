#include "arm/planning/grasp.hpp"

#include <gtest/gtest.h>

#include "arm/kinematics/collision.hpp"
#include "arm/model/calibration.hpp"

namespace arm {
namespace {

const Eigen::Vector3d kBottleCam(76.35, 1.62, 438.5);      // Table 4.6
const Eigen::Vector3d kTable52(35.6, 421.8, -58.3);        // Table 5.2 destination
const Eigen::Vector3d kTrayLeftCam(281.1, -62.2, 533);     // Table 4.6
const Eigen::Vector3d kTrayRightCam(-145.8, -62.2, 533);
// Under the platform shelf, hidden behind it from the camera: base (0, 500, 250) with the
// dc-arm default calibration.
const Eigen::Vector3d kBehindPlatformCam(40.75, -306.68, 516.7);

// Independent check of a plan: every path between successive steps sampled ten times finer
// than the planner does (0.5 mm of motion), limits and clearance; the planner's 5 mm sampling
// may be optimistic by up to 2.5 mm, so that is the tolerance.
void expect_safe(const Model& m, const std::vector<Obstacle>& obs, const GraspPlan& plan,
                 double clearance) {
    ASSERT_FALSE(plan.steps.empty());
    for (size_t i = 1; i < plan.steps.size(); ++i) {
        const JointVector a = plan.steps[i - 1].q, b = plan.steps[i].q;
        EXPECT_FALSE(first_joint_outside_limits(m, b)) << step_label(plan.steps[i]);
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() * 740 / 0.5)));
        for (int k = 0; k <= n; ++k) {
            JointVector q = a + (b - a) * (static_cast<double>(k) / n);
            Clearance c = arm_clearance(m, q, obs);
            ASSERT_GE(c.distance, clearance - 2.5) << "step " << i << " " << step_label(plan.steps[i]);
        }
    }
}

// The transit steps move one joint each, in an order consistent with `order`.
void expect_transit_order(const GraspPlan& plan, const std::array<int, kThesisJointCount>& order) {
    std::vector<int> moved;
    JointVector prev = plan.steps.front().q;
    for (const PlanStep& s : plan.steps) {
        if (s.kind == StepKind::transit) {
            int changed = 0;
            for (int j = 0; j < kThesisJointCount; ++j)
                if (std::abs(s.q[j] - prev[j]) > 1e-12) {
                    ++changed;
                    EXPECT_EQ(j, s.joint);
                }
            EXPECT_EQ(changed, 1);
            moved.push_back(s.joint);
        }
        prev = s.q;
    }
    size_t k = 0;
    for (int j : order)
        if (k < moved.size() && moved[k] == j) ++k;
    EXPECT_EQ(k, moved.size()) << "transit joints not in the order " << joint_order_text(order);
}

TEST(Grasp, ThesisBottleWithTheDefaultCalibration) {
    const Model m = *builtin_model("dc-arm");
    const Calibration c = *builtin_calibration("dc-arm");
    GraspOptions opt;  // horizontal approach, default order, 80 mm pre-grasp, 50 mm lift
    PlanOutcome r = plan_grasp(m, c.obstacles, c.camera_to_base * kBottleCam, c.up(), opt);
    ASSERT_TRUE(r.ok) << r.message;
    const GraspPlan& p = r.plan;
    EXPECT_LT((fk_position(m, p.grasp_q) - kTable52).norm(), 0.5);
    EXPECT_TRUE(p.preferred_order);
    EXPECT_EQ(p.order, kThesisOrder);
    EXPECT_TRUE(p.first_problem.empty()) << p.first_problem;
    expect_transit_order(p, kThesisOrder);
    expect_safe(m, c.obstacles, p, opt.clearance_mm);
    // The approach is level, the pre-grasp 80 mm back along it, the lift 50 mm straight up.
    EXPECT_LT(std::abs(p.approach.dot(c.up())), 1e-6);
    std::vector<StepKind> kinds;
    for (auto& s : p.steps) kinds.push_back(s.kind);
    ASSERT_GE(kinds.size(), 6u);
    EXPECT_EQ(kinds.front(), StepKind::home);
    EXPECT_EQ(kinds[1], StepKind::gripper_open);
    const size_t g = kinds.size() - 3;
    EXPECT_EQ(kinds[g], StepKind::grasp);
    EXPECT_EQ(kinds[g + 1], StepKind::gripper_close);
    EXPECT_EQ(kinds[g + 2], StepKind::lift);
    EXPECT_EQ(kinds[g - 1], StepKind::transit);
    const Eigen::Vector3d pre = fk_position(m, p.steps[g - 1].q);
    EXPECT_LT((pre - (kTable52 - 80 * p.approach)).norm(), 0.5);
    EXPECT_LT((fk_position(m, p.steps[g + 2].q) - (kTable52 + 50 * c.up())).norm(), 0.5);
    EXPECT_EQ(verify_plan(m, c.obstacles, p, opt), "");
}

TEST(Grasp, TrayWithBothArmsAsMirrorImages) {
    const Model right = *builtin_model("dc-arm"), left = *builtin_model("dc-arm-left");
    const Calibration cr = *builtin_calibration("dc-arm"), cl = *builtin_calibration("dc-arm-left");
    GraspOptions opt;
    opt.approach = ApproachPreference::above;
    const Eigen::Vector3d tr = cr.camera_to_base * kTrayRightCam, tl = cl.camera_to_base * kTrayLeftCam;
    PlanOutcome pr = plan_grasp(right, cr.obstacles, tr, cr.up(), opt);
    PlanOutcome pl = plan_grasp_mirrored(left, cl.obstacles, tl, cl.up(), opt);
    ASSERT_TRUE(pr.ok) << pr.message;
    ASSERT_TRUE(pl.ok) << pl.message;
    EXPECT_LT((fk_position(right, pr.plan.grasp_q) - tr).norm(), 0.5);
    EXPECT_LT((fk_position(left, pl.plan.grasp_q) - tl).norm(), 0.5);
    ASSERT_EQ(pr.plan.steps.size(), pl.plan.steps.size());
    for (size_t i = 0; i < pr.plan.steps.size(); ++i) {
        EXPECT_EQ(pr.plan.steps[i].kind, pl.plan.steps[i].kind);
        EXPECT_LT((pr.plan.steps[i].q + pl.plan.steps[i].q).cwiseAbs().maxCoeff(), 1e-9) << i;
    }
    expect_transit_order(pr.plan, kThesisOrder);
    expect_safe(right, cr.obstacles, pr.plan, opt.clearance_mm);
    expect_safe(left, cl.obstacles, pl.plan, opt.clearance_mm);
    // From above: the approach points down as far as the arm reaches.
    EXPECT_GT(pr.plan.approach.dot(-cr.up()), 0.5);
}

TEST(Grasp, BehindThePlatformTheDefaultOrderCollidesAndAnotherWorks) {
    const Model m = *builtin_model("dc-arm");
    const Calibration c = *builtin_calibration("dc-arm");
    const Eigen::Vector3d target = c.camera_to_base * kBehindPlatformCam;
    GraspOptions strict;
    strict.alternatives = false;
    PlanOutcome r = plan_grasp(m, c.obstacles, target, c.up(), strict);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.message.find("transit"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("platform"), std::string::npos) << r.message;
    GraspOptions opt;
    r = plan_grasp(m, c.obstacles, target, c.up(), opt);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_FALSE(r.plan.preferred_order);
    EXPECT_NE(r.plan.order, kThesisOrder);
    EXPECT_NE(r.plan.first_problem.find("platform"), std::string::npos) << r.plan.first_problem;
    expect_transit_order(r.plan, r.plan.order);
    expect_safe(m, c.obstacles, r.plan, opt.clearance_mm);
    EXPECT_LT((fk_position(m, r.plan.grasp_q) - target).norm(), 0.5);
}

TEST(Grasp, UnreachableAndBlockedTargetsSayWhy) {
    const Model m = *builtin_model("dc-arm");
    const Calibration c = *builtin_calibration("dc-arm");
    GraspOptions opt;
    PlanOutcome r = plan_grasp(m, c.obstacles, c.camera_to_base * Eigen::Vector3d(0, 0, 1500), c.up(), opt);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.message.find("out of reach"), std::string::npos) << r.message;
    // Inside the platform shelf: every configuration that reaches it collides with it.
    r = plan_grasp(m, c.obstacles, Eigen::Vector3d(0, 450, 80), c.up(), opt);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.message.find("platform"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("no collision-free plan"), std::string::npos) << r.message;
    // Home itself inside an obstacle.
    std::vector<Obstacle> wall = {{"wall", Box{{-50, -50, 300}, {50, 50, 350}}}};
    r = plan_grasp(m, wall, kTable52, c.up(), opt);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.message.find("home"), std::string::npos) << r.message;
}

TEST(Grasp, TogetherReturnHomeAndOrders) {
    const Model m = *builtin_model("dc-arm");
    const Calibration c = *builtin_calibration("dc-arm");
    GraspOptions opt;
    opt.together = true;
    opt.return_home = true;
    // Thesis 4.5: with all joints moving at once the arm can hit the platform. It does here.
    PlanOutcome r = plan_grasp(m, c.obstacles, kTable52, c.up(), opt);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.message.find("all joints together"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("platform"), std::string::npos) << r.message;
    // Not a near miss: with a 0.5 mm clearance the forearm still goes into the platform.
    opt.clearance_mm = 0.5;
    r = plan_grasp(m, c.obstacles, kTable52, c.up(), opt);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.message.find("hits the platform"), std::string::npos) << r.message;
    // A target above the platform's front edge is fine with all joints together.
    opt.clearance_mm = 20;
    opt.approach = ApproachPreference::any;
    r = plan_grasp(m, c.obstacles, Eigen::Vector3d(0, 300, -300), c.up(), opt);
    ASSERT_TRUE(r.ok) << r.message;
    int transit = 0;
    for (auto& s : r.plan.steps)
        if (s.kind == StepKind::transit) {
            ++transit;
            EXPECT_EQ(s.joint, -1);
        }
    EXPECT_EQ(transit, 1);
    EXPECT_EQ(r.plan.steps.back().kind, StepKind::return_transit);
    EXPECT_LT(r.plan.steps.back().q.cwiseAbs().maxCoeff(), 1e-12);
    expect_safe(m, c.obstacles, r.plan, opt.clearance_mm);

    opt.together = false;
    opt.approach = ApproachPreference::horizontal;
    r = plan_grasp(m, c.obstacles, kTable52, c.up(), opt);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LT(r.plan.steps.back().q.cwiseAbs().maxCoeff(), 1e-12);
    std::array<int, kThesisJointCount> back;
    std::reverse_copy(kThesisOrder.begin(), kThesisOrder.end(), back.begin());
    std::vector<int> ret;
    for (auto& s : r.plan.steps)
        if (s.kind == StepKind::return_transit) ret.push_back(s.joint);
    size_t k = 0;
    for (int j : back)
        if (k < ret.size() && ret[k] == j) ++k;
    EXPECT_EQ(k, ret.size());

    std::array<int, kThesisJointCount> o;
    std::string err;
    ASSERT_TRUE(parse_joint_order("4,2,1,3,5", o, err));
    EXPECT_EQ(o, kThesisOrder);
    ASSERT_TRUE(parse_joint_order("12345", o, err));
    EXPECT_EQ(o, (std::array<int, kThesisJointCount>{0, 1, 2, 3, 4}));
    EXPECT_FALSE(parse_joint_order("1,2,3,4", o, err));
    EXPECT_FALSE(parse_joint_order("1,1,3,4,5", o, err));
    EXPECT_FALSE(parse_joint_order("1,2,3,4,6", o, err));
    EXPECT_NE(err.find("each once"), std::string::npos);
    EXPECT_EQ(joint_order_text(kThesisOrder), "θ4 θ2 θ1 θ3 θ5");
}

}  // namespace
}  // namespace arm
