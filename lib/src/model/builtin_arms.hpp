// The built-in models that are not the thesis arms, each in its own file with its sources cited
// beside the facts (model.cpp builds the thesis arms and lists every built-in).
#pragma once

#include "arm/model/model.hpp"

namespace arm::detail {

//! ROBOTIS OpenManipulator-X (RM-X52-TNM): four XM430-W350 joints and a gripper on Protocol 2.0
//! (openmanipulator_x.cpp).
Model make_openmanipulator_x();

//! Universal Robots UR5: six revolute joints, kinematics only (ur5.cpp).
Model make_ur5();

}  // namespace arm::detail
