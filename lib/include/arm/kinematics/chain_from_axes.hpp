// A serial chain from where its joints' axes lie at q = 0. Any sequence of revolute and prismatic
// joints can be written as DH rows: each joint is a line in space (a point on it and a direction;
// for a prismatic joint only the direction matters), and DH frames are chosen anew along the
// common normals of consecutive lines, with a base and a tool transform taking up the rest. This is
// how a description whose joint axes are not DH z axes (a URDF: an origin and an axis per joint)
// becomes a SerialChain without a per-joint fixed transform: the chain gives the same tool pose for
// every q, while its intermediate frames are the DH frames, not the description's links.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "arm/kinematics/chain.hpp"

namespace arm {

struct AxisJoint {
    ChainJoint joint;  //!< name, type, limits, velocity (its dh is ignored and recomputed)
    Eigen::Vector3d point = Eigen::Vector3d::Zero();       //!< on the axis, world frame, at q = 0 [mm]
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  //!< positive q turns / moves along it
};

//! Modified (Craig) DH rows for `axes` (1 to kMaxChainJoints, directions not zero) whose tool
//! frame at q = 0 is `tool_at_zero` (world frame): chain_fk of the result at any q is the pose the
//! axes' description gives at q (the same positive sense of each joint, the same zero).
SerialChain chain_from_axes(const std::vector<AxisJoint>& axes, const Eigen::Isometry3d& tool_at_zero);

}  // namespace arm
