// A URDF's chain from a base link to a tip link as a SerialChain (chain.hpp). Fixed joints are
// folded into the next moving joint; revolute, continuous and prismatic joints become the chain's
// joints, with their limits and velocities (metres become mm). A URDF joint turns about any axis
// of its own frame, which is rarely a DH z axis, so the chain is rebuilt in modified DH from the
// joints' axis lines at zero (chain_from_axes.hpp): the tool frame (the tip link's) is the URDF's
// for every q, the intermediate frames are DH frames (docs/kinematics.md, "URDF").
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "arm/kinematics/chain.hpp"

namespace arm {

//! A continuous joint's range in the chain [rad]: one whole turn, every orientation once.
inline constexpr double kContinuousJointRange = kPi;

//! The joints from `base_link` to `tip_link` of the URDF text `xml`. Throws ModelError (model.hpp)
//! naming `origin` and the joint or link at fault: the XML does not parse, a link is missing, the
//! tip is not below the base, a joint is floating or planar or mimics another, a moving joint's
//! axis is zero, or there are not 1 to kMaxChainJoints moving joints.
SerialChain chain_from_urdf(std::string_view xml, const std::string& base_link, const std::string& tip_link,
                            const std::string& origin);

//! A URDF's root link and its leaf links (those no joint leaves), the leaves in name order: what a
//! tool names when it is not told which chain to read. Throws ModelError as chain_from_urdf.
struct UrdfLinks {
    std::string root;
    std::vector<std::string> leaves;
};
UrdfLinks urdf_links(std::string_view xml, const std::string& origin);

}  // namespace arm
