// Whether joint angles are inside a model's limits: the one test every part applies (IK, the
// encoder's safety check, the grasp planner, the tools).
#pragma once

#include <optional>

#include "arm/model/model.hpp"

namespace arm {

//! How far outside a limit a joint may be and still count as inside [rad]: answers computed at a
//! limit (the IK's singular rule clamps onto it, then recomputes a joint from the pose) land a
//! few ulps (~1e-15) beyond it. The one tolerance of "inside": the IK applies it once, when it
//! tests a value, never when it constructs one (docs/kinematics.md, Tolerances).
inline constexpr double kLimitTolerance = 1e-9;

//! Index of the first joint outside the model's limits (with `tolerance` [rad]), or nullopt.
std::optional<int> first_joint_outside_limits(const Model& model, const JointVector& q,
                                              double tolerance = kLimitTolerance);

}  // namespace arm
