// A model's Dynamixel servos as a URDF's <ros2_control> block, so that ROS 2's controller manager
// drives the arm of the URDF (urdf_write.hpp) through a Dynamixel hardware plugin: the hardware
// (plugin, port, baud rate) and one <joint> per arm joint with its servo's id, commanded in
// position, reporting position and velocity.
//
// The element and parameter names are those of dynamixel-community/dynamixel_hardware
// (dynamixel_hardware/src/dynamixel_hardware.cpp: the hardware parameters port_name and baud_rate,
// each joint's parameter id; open_manipulator_x_robot/urdf/open_manipulator_x.ros2_control.xacro:
// the plugin dynamixel_hardware/DynamixelHardware, the <joint> interfaces), whose driver
// (DynamixelWorkbench) speaks Protocol 1.0 and 2.0. ROBOTIS's own dynamixel_hardware_interface
// (ROBOTIS-GIT/dynamixel_hardware_interface, src/dynamixel/dynamixel.cpp) opens the bus with
// DynamixelSDK's default packet handler, Protocol 2.0 only, and keys servos on <gpio> elements
// rather than joints; this block is not for it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "arm/model/model.hpp"

namespace arm {

//! The hardware plugin the block names (dynamixel-community/dynamixel_hardware).
inline constexpr std::string_view kRos2DynamixelPlugin = "dynamixel_hardware/DynamixelHardware";

//! Why `model` gets no block, or "" when it does: its servos are not Dynamixel servos (protocol
//! dc or none: a URDF's chain, ur5), or a joint is not one servo in the servo's own sense (two in
//! tandem: the plugin would command one of them against the other; mirrored; its zero not the
//! servo's centre, which the plugin reads as 0 rad), or a joint is prismatic.
std::string ros2_control_problem(const Model& model);

//! The <ros2_control> element (indented by two, for urdf_of_chain's `elements`) of a model that
//! ros2_control_problem accepts: named after the model, the plugin on serial device `port` at the
//! model's baud rate, a <joint> per arm joint named `joint_names[i]` (urdf_joint_names) with the
//! id of its servo. The gripper, which the URDF does not hold, has none. "" for a model that
//! ros2_control_problem refuses.
std::string ros2_control_xml(const Model& model, const std::vector<std::string>& joint_names, std::string_view port);

}  // namespace arm
