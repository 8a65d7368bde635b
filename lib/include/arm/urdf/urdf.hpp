// Part `urdf`: robot descriptions of the ROS world as serial chains, and serial chains as them.
//
// What it is: a URDF's chain from a base link to a tip link read into a SerialChain
// (urdf_read.hpp), any SerialChain written as a URDF (urdf_write.hpp), and a model's Dynamixel
// servos as the URDF's <ros2_control> block (ros2_control.hpp). The XML is parsed by
// urdfdom (Debian's liburdfdom-dev), the reference parser of the format.
//
// What it may include: base, model, kinematics. It does no I/O: it takes and returns text, the
// tools read and write the files.
#pragma once

#include "arm/urdf/ros2_control.hpp"
#include "arm/urdf/urdf_read.hpp"
#include "arm/urdf/urdf_write.hpp"
