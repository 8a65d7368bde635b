// Any serial arm of 1 to 8 joints, revolute or prismatic, described by standard or modified
// (Craig) DH parameters with a base and a tool transform: forward kinematics, every joint's
// frame, the geometric Jacobian and manipulability. The thesis arms' closed forms
// (fk.hpp, ik.hpp) are special cases of this chain (chain_of_model); this is the general path.
//
// Conventions. Standard DH, joint i: T = Rot(z, θ) Trans(z, d) Trans(x, a) Rot(x, α), the joint
// moving about / along the z axis of the frame before it. Modified DH (Craig 1989), joint i:
// T = Rot(x, α) Trans(x, a) Rot(z, θ) Trans(z, d), the row holding the α and a of the link
// before the joint, which moves about / along its own frame's z axis. A revolute joint adds q
// [rad] to θ (θ = q + theta_offset), a prismatic one adds q [mm] to d. Lengths in mm.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "arm/base/units.hpp"
#include "arm/model/model.hpp"

namespace arm {

inline constexpr int kMaxChainJoints = kMaxJoints;  // model.hpp's, with JointType and DhConvention

struct ChainJoint {
    std::string name;
    JointType type = JointType::revolute;
    DhRow dh;           //!< α, a, d, θ offset (model.hpp); d is the offset added to a prismatic q
    double min = -kPi;  //!< limits [rad] or [mm]
    double max = kPi;
    double max_velocity = 0;  //!< [rad/s] or [mm/s]; 0 = not given
};

struct SerialChain {
    DhConvention convention = DhConvention::standard;
    std::vector<ChainJoint> joints;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  //!< world to the first DH frame
    Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();  //!< last DH frame to the tool
};

//! Joint values q1..qn [rad or mm], at most kMaxChainJoints: no heap allocation. The model's
//! JointVector (model.hpp): one type.
using ChainVector = JointVector;
//! The geometric Jacobian: 6 x n, rows vx vy vz [mm per rad or mm per mm] then ωx ωy ωz [rad per
//! rad, 0 for a prismatic joint], in the world (base) frame, for the tool frame's origin.
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxChainJoints>;

//! Why a chain cannot be used ("8 joints at most", "joint 3: a is not finite"), or nullopt.
std::optional<std::string> chain_problem(const SerialChain& chain);

//! The tool pose in the world frame. `q` has one value per joint.
Eigen::Isometry3d chain_fk(const SerialChain& chain, const ChainVector& q);

//! Each joint's frame in the world frame after it moves: frames[i] is the frame joint i + 1
//! leaves (for standard DH the frame whose z axis the next joint moves about), then the tool.
//! frames has n + 1 entries.
void chain_frames(const SerialChain& chain, const ChainVector& q,
                  std::vector<Eigen::Isometry3d>& frames);

//! The geometric Jacobian at q (see ChainJacobian). It walks the whole chain, so it also gives
//! the tool pose (chain_fk's) when `pose` is not null: a caller that needs both needs one walk.
ChainJacobian chain_jacobian(const SerialChain& chain, const ChainVector& q,
                             Eigen::Isometry3d* pose = nullptr);

//! Yoshikawa's manipulability sqrt(det(J Jᵀ)) of the rows in `rows` (6: the whole Jacobian; 3:
//! the position rows only, for arms of fewer than six joints), 0 at a singularity.
double manipulability(const ChainJacobian& jacobian, int rows = 6);

//! Any model (model.hpp) as a chain: its convention, joint types, DH rows, limits, speeds, base
//! and tool offsets (tool_transform).
SerialChain chain_of_model(const Model& model);

//! A kinematics-only model (protocol none, no gripper) of the chain: its convention, joints
//! (names, types, DH rows, limits, speeds; no acceleration limits), base and tool as offsets
//! (offset_of_transform). chain_of_model gives the chain back, to rounding.
Model model_of_chain(const SerialChain& chain, std::string name, std::string description);

//! A frame offset (the model's tool or base) as a transform: Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) [mm].
Eigen::Isometry3d tool_transform(const FrameOffset& tool);
//! The offset of a transform: tool_transform(offset_of_transform(t)) is t, to rounding.
FrameOffset offset_of_transform(const Eigen::Isometry3d& t);

}  // namespace arm
