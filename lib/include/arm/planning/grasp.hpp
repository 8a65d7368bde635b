// Grasp planning (thesis 4.5): from a target point in the arm's base frame to a checked
// sequence of configurations: home, a joint-by-joint transit to the pre-grasp (default order
// θ4, θ2, θ1, θ3, θ5), the grasp, gripper close, lift, and optionally back home. Every path
// between successive configurations is sampled and checked against the obstacles (links as
// segments, with a clearance) and the joint limits; other IK branches and joint orders are
// tried when the preferred one collides. Built on the public IK API (ik.hpp).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "arm/kinematics/collision.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/model/model.hpp"

namespace arm {

//! How the gripper should come to the target.
enum class ApproachPreference {
    horizontal,  //!< approach direction level (a bottle): the gripper comes from the side
    above,       //!< approach pointing down, as near vertical as the arm reaches (a tray)
    any,         //!< position only: the IK family member nearest home
};

//! The thesis's transit order θ4, θ2, θ1, θ3, θ5 as 0-based joint indices.
inline constexpr std::array<int, kThesisJointCount> kThesisOrder = {3, 1, 0, 2, 4};

struct GraspOptions {
    double pre_grasp_mm = 80;  //!< pre-grasp: this far back along the approach [mm]
    double lift_mm = 50;       //!< lift after closing the gripper, straight up [mm]
    bool return_home = false;  //!< end with a transit back to home (the order reversed)
    std::array<int, kThesisJointCount> order = kThesisOrder;  //!< transit order, 0-based joints
    bool together = false;     //!< transit with all joints at once instead of one by one
    bool alternatives = true;  //!< try other IK branches and orders when the preferred collides
    ApproachPreference approach = ApproachPreference::horizontal;
    double clearance_mm = 20;  //!< every link must stay this far from every obstacle [mm]
    //! Paths are checked at configurations no point of the arm moves more than this between
    //! [mm]: a reported clearance may be optimistic by up to half of it.
    double check_step_mm = 5;
    JointVector home = JointVector::Zero(kThesisJointCount);  //!< where the plan starts (and ends) [rad]
};

enum class StepKind { home, gripper_open, transit, grasp, gripper_close, lift, return_transit };

struct PlanStep {
    StepKind kind = StepKind::home;
    int joint = -1;  //!< transit steps: the 0-based joint moved alone; -1 all joints together
    JointVector q = JointVector::Zero(kThesisJointCount);                  //!< configuration at the step's end
    Eigen::Vector3d position = Eigen::Vector3d::Zero();   //!< tool position there [mm]
    double clearance = 0;  //!< smallest link-obstacle distance along the step [mm]
    std::string closest;   //!< "forearm / platform": what came nearest (empty: no obstacles)
};

//! Short label of a step, e.g. "home", "transit θ4", "grasp", "lift".
std::string step_label(const PlanStep& step);

struct GraspPlan {
    std::vector<PlanStep> steps;
    std::array<int, kThesisJointCount> order = kThesisOrder;  //!< the transit order used
    bool together = false;
    bool preferred_order = true;  //!< the order asked for (default: the thesis's) was used
    Eigen::Vector3d target = Eigen::Vector3d::Zero();    //!< [mm], base frame
    Eigen::Vector3d approach = Eigen::Vector3d::UnitZ(); //!< reached approach (unit)
    double approach_error = 0;  //!< angle between wanted and reached approach [rad]
    int candidate = 0;          //!< which grasp configuration (0 = nearest home) was used
    int candidates = 0;         //!< how many grasp configurations there were
    JointVector grasp_q = JointVector::Zero(kThesisJointCount);  //!< the grasp configuration [rad]
    double min_clearance = 0;   //!< over the whole plan [mm]
    //! Why earlier tries (the preferred order, nearer grasp configurations) were not used:
    //! the first problem met; empty when the first try worked.
    std::string first_problem;
};

struct PlanOutcome {
    bool ok = false;
    GraspPlan plan;
    //! When !ok: why, for a person: "out of reach ...", or which step collides with what.
    std::string message;
    int attempts = 0;  //!< grasp configurations × orders tried
};

//! Plans a grasp of `target` [mm, base frame]; `up` is the world's up direction in the base
//! frame (Calibration::up()), for "horizontal", "above" and the lift.
PlanOutcome plan_grasp(const Model& model, const std::vector<Obstacle>& obstacles,
                       const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                       const GraspOptions& options);

//! Plans the partner arm of a mirror-built pair (dc-arm-left) as the mirror image of a plan:
//! the problem is reflected across its base's x = 0 plane, planned with the joint limits
//! mirrored, and every joint angle negated (FK(-q) is FK(q) with x negated). The result is
//! checked against the partner's own limits and obstacles; if the mirror plan fails that
//! check, the partner is planned directly.
PlanOutcome plan_grasp_mirrored(const Model& partner, const std::vector<Obstacle>& obstacles,
                                const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                                const GraspOptions& options);

//! Independent re-check of a finished plan: every path between successive steps sampled as
//! plan_grasp does, limits and clearance. Empty when clean, else what is wrong.
std::string verify_plan(const Model& model, const std::vector<Obstacle>& obstacles,
                        const GraspPlan& plan, const GraspOptions& options);

//! "θ4 θ2 θ1 θ3 θ5" for a 0-based order.
std::string joint_order_text(const std::array<int, kThesisJointCount>& order);

//! The 0-based joint order from text like "4,2,1,3,5" or "42135" (1-based joints, each once).
//! Returns false with `error` set when it is not a permutation of 1..5.
bool parse_joint_order(const std::string& text, std::array<int, kThesisJointCount>& order, std::string& error);

}  // namespace arm
