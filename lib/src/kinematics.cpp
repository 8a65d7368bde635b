#include "arm/kinematics.hpp"

#include <cmath>

namespace arm {

namespace {

// Accumulates one DH step, T ← T · Rot(z,θ) · Trans(z,d) · Trans(x,a) · Rot(x,α), on a rotation
// matrix and an origin kept apart: 27 multiplications for the rotation, no 4x4 products.
inline void dh_step(Eigen::Matrix3d& R, Eigen::Vector3d& p, const DhRow& row, double q) {
    const double th = q + row.theta_offset;
    const double ct = std::cos(th), st = std::sin(th);
    const double ca = std::cos(row.alpha), sa = std::sin(row.alpha);
    // Columns of Rot(z,θ)·Rot(x,α): x' = (ct, st, 0), y' = (-st ca, ct ca, sa), z' = (st sa, -ct sa, ca).
    const Eigen::Vector3d x = R.col(0) * ct + R.col(1) * st;
    const Eigen::Vector3d y = -R.col(0) * st + R.col(1) * ct;  // Rot(z,θ) y axis, before Rot(x,α)
    // Translation: d along the old z axis, a along the new x axis.
    p += R.col(2) * row.d + x * row.a;
    const Eigen::Vector3d z = R.col(2);
    R.col(0) = x;
    R.col(1) = y * ca + z * sa;
    R.col(2) = -y * sa + z * ca;
}

}  // namespace

Eigen::Isometry3d forward_kinematics(const Model& model, const JointVector& q) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = 0; i < kJointCount; ++i) dh_step(R, p, model.joints[i].dh, q[i]);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = p;
    return T;
}

Eigen::Vector3d fk_position(const Model& model, const JointVector& q) {
    // The last joint's rotation does not move the tool origin (it lies on joint 5's axis only
    // when a5 = 0; keep the general step so models with a5 != 0 stay correct).
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = 0; i < kJointCount; ++i) dh_step(R, p, model.joints[i].dh, q[i]);
    return p;
}

std::array<Eigen::Vector3d, kJointCount + 1> frame_origins(const Model& model, const JointVector& q) {
    std::array<Eigen::Vector3d, kJointCount + 1> out;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    out[0] = p;
    for (int i = 0; i < kJointCount; ++i) {
        dh_step(R, p, model.joints[i].dh, q[i]);
        out[i + 1] = p;
    }
    return out;
}

std::optional<int> first_joint_outside_limits(const Model& model, const JointVector& q,
                                              double tolerance) {
    for (int i = 0; i < kJointCount; ++i) {
        const Joint& j = model.joints[i];
        if (!(q[i] >= j.min - tolerance && q[i] <= j.max + tolerance)) return i;
    }
    return std::nullopt;
}

}  // namespace arm
