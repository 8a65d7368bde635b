// Forward kinematics of any model (its DH chain, chain.hpp's conventions, then its tool offset),
// with the closed form of the thesis's 5-DOF structure (thesis eq. 3.10, Table 3.1) as a fast
// path. Free functions over a constant model, as in Pinocchio: forward_kinematics(model, q).
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "arm/base/units.hpp"
#include "arm/model/limits.hpp"
#include "arm/model/model.hpp"

namespace arm {

//! Pose of the tool frame (frame n, then the tool offset) in the base frame; translation in mm.
//! `q` has one value per joint of the model.
Eigen::Isometry3d forward_kinematics(const Model& model, const JointVector& q);

//! Position of the tool frame origin [mm]; cheaper than the full pose.
Eigen::Vector3d fk_position(const Model& model, const JointVector& q);

//! Origins of frames 0..n in the base frame [mm] (index 0 is the base), then the tool's when the
//! model has a tool offset: n + 1 or n + 2 points, in a fixed array (no heap allocation).
struct FrameOrigins {
    std::array<Eigen::Vector3d, kMaxJoints + 2> point;
    int count = 0;
    const Eigen::Vector3d& operator[](int i) const { return point[static_cast<size_t>(i)]; }
    int size() const { return count; }
    const Eigen::Vector3d* begin() const { return point.data(); }
    const Eigen::Vector3d* end() const { return point.data() + count; }
};

//! The frame origins at q, for plotting and for collision checks of the links as segments
//! between successive distinct origins.
FrameOrigins frame_origins(const Model& model, const JointVector& q);

}  // namespace arm
