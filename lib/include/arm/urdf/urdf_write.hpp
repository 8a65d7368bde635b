// Any SerialChain as a URDF: links base_link, link_1 .. link_n and tool, one URDF joint per chain
// joint (revolute or prismatic, its limits and velocity), the tool a fixed joint. Each link is
// drawn and weighed as a solid aluminium cylinder from its joint to the next, so that simulators
// get sane masses and inertias. kdl_parser and chain_from_urdf compute chain_fk's tool pose from it.
#pragma once

#include <string>
#include <string_view>

#include "arm/kinematics/chain.hpp"

namespace arm {

//! The URDF text of `chain`, the robot named `robot_name`. Lengths in metres, angles in radians.
std::string urdf_of_chain(const SerialChain& chain, std::string_view robot_name);

}  // namespace arm
