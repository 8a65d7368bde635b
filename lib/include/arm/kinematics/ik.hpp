// Closed-form inverse kinematics of the 5-DOF chain (thesis section 3.4, corrected: see
// docs/kinematics.md and docs/thesis-errata.md, items 1-8). For models of the thesis's structure
// only (model.hpp, has_thesis_structure): every other model, or a seed of other than five joints,
// gets IkStatus::wrong_structure (ik_pose_all: no solution); numeric_ik.hpp serves any model.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

#include "arm/kinematics/fk.hpp"
#include "arm/model/model.hpp"

namespace arm {

//! A pose record's elbow point (position - d5 * approach) may miss the upper arm's sphere by this
//! much [mm] (printed, rounded poses) and is then solved for the direction it gives.
inline constexpr double kPoseSlack = 0.01;

enum class IkStatus {
    ok,
    out_of_reach,    //!< no configuration reaches the target at all
    outside_limits,  //!< reachable, but only with a joint outside the model's limits
    wrong_structure, //!< the model is not of the thesis's structure (or the seed not of 5 joints)
};

struct IkResult {
    IkStatus status = IkStatus::ok;
    JointVector q = JointVector::Zero(kThesisJointCount);  //!< the answer [rad] (valid when status == ok)
    bool singular = false;         //!< a singular configuration: a documented rule chose q
    double approach_error = 0;     //!< approach records: angle between wanted and reached [rad]
    double swivel = 0;             //!< elbow swivel angle of the answer [rad] (docs/kinematics.md)
    std::string message;           //!< why it failed, for the user (no "line N:" prefix)
};

//! All exact solutions of a full pose (up to four), ignoring joint limits, nearest the seed
//! first. Each joint value is its representative (±360°) inside the limits nearest the seed, or in
//! (-180°, 180°] when none is inside. Singular branches (s2 = 0 or s4 = 0, two joints on one
//! axis, so only their sum or difference is fixed) take the pair nearest the seed, inside the
//! limits: the correction is shared equally (docs/kinematics.md). Returns the number written.
//! Zero when the pose is out of reach (elbow point off the upper arm's sphere by > kPoseSlack).
int ik_pose_all(const Model& model, const Eigen::Isometry3d& target, const JointVector& seed,
                std::array<JointVector, 4>& solutions);

//! The solution of a pose nearest the seed within the joint limits.
IkResult ik_pose(const Model& model, const Eigen::Isometry3d& target, const JointVector& seed);

struct PositionIkOptions {
    std::optional<double> swivel;  //!< pin the elbow swivel angle [rad]
    std::optional<double> roll;    //!< θ5 [rad]; default keeps the seed's θ5
};

//! Position target [mm]: of the one-parameter family (θ5 free, the elbow's swivel), the member
//! nearest the seed in joint space, within limits, found over the whole family.
IkResult ik_position(const Model& model, const Eigen::Vector3d& target, const JointVector& seed,
                     const PositionIkOptions& options = {});

//! Position plus approach direction (z axis of the tool frame, need not be unit): the member
//! of the family whose approach is nearest the one given; reports the angle left between them.
IkResult ik_approach(const Model& model, const Eigen::Vector3d& target,
                     const Eigen::Vector3d& approach, const JointVector& seed,
                     const PositionIkOptions& options = {});

}  // namespace arm
