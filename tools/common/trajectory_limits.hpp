// arm-traj's joint limits: the model's speed and acceleration limits, lowered by --max-speed and
// --max-accel, and taken from them where the model gives none. A URDF model (urdf_model) gives
// each joint's velocity but no acceleration: urdfdom's <limit> holds lower, upper, effort and
// velocity only. No default is made up for it, since a move timed with an acceleration the arm
// cannot reach is one it does not follow: the user, who knows the arm, gives --max-accel.
#pragma once

#include <optional>
#include <string>

#include "arm/model/model.hpp"
#include "arm/planning/trajectory.hpp"

namespace armcli {

//! Each joint's max_speed [rad/s] and max_accel [rad/s²] of `model`, each lowered to the option
//! (--max-speed [deg/s], --max-accel [deg/s²]) when given; a joint whose model value is 0 ("not
//! given": every acceleration of a URDF, a URDF velocity of 0) takes the option's value. With a
//! limit in neither, nullopt and `error` saying which joint lacks what and which option gives it.
std::optional<arm::JointLimits> trajectory_limits(const arm::Model& model, std::optional<double> max_speed_deg_s,
                                                  std::optional<double> max_accel_deg_s2, std::string& error);

}  // namespace armcli
