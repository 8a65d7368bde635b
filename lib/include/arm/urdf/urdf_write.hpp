// Any SerialChain as a URDF: links base_link, link_1 .. link_n and tool, one URDF joint per chain
// joint (revolute or prismatic, its limits and velocity), the tool a fixed joint. Each link is
// drawn and weighed as a solid aluminium cylinder from its joint to the next, so that simulators
// get sane masses and inertias. kdl_parser and chain_from_urdf compute chain_fk's tool pose from it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "arm/kinematics/chain.hpp"

namespace arm {

//! The URDF text of `chain`, the robot named `robot_name`. Lengths in metres, angles in radians.
//! `elements` (XML, each line indented by two) go into <robot> after the links and joints: a
//! <ros2_control> block (ros2_control.hpp).
std::string urdf_of_chain(const SerialChain& chain, std::string_view robot_name, std::string_view elements = {});

//! The names urdf_of_chain gives the chain's joints: the chain's own when they are all given and
//! distinct (URDF needs both), else joint_1 .. joint_n.
std::vector<std::string> urdf_joint_names(const SerialChain& chain);

}  // namespace arm
