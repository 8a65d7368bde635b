// One joint's DH transform written out as a rotation and a translation, with the sines and cosines
// of the link's constant α computed once (DhLink) instead of per evaluation. Internal to the
// library: chain.cpp's FK and Jacobian walk the chain with it, numeric_ik keeps the links of one
// solve. The conventions are chain.hpp's.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "arm/kinematics/chain.hpp"
#include "kinematics/fast_trig.hpp"

namespace arm::detail {

struct DhLink {
    double cos_alpha = 1, sin_alpha = 0;
    double a = 0, d = 0, theta_offset = 0;  // [mm], [mm], [rad]
    bool revolute = true;
};

inline DhLink dh_link(const ChainJoint& j) {
    return {std::cos(j.dh.alpha), std::sin(j.dh.alpha), j.dh.a, j.dh.d, j.dh.theta_offset,
            j.type == JointType::revolute};
}

//! A rigid transform as its rotation and translation (the last row of a 4x4 is never stored).
struct Rigid {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

//! The transform a joint contributes when its θ has sine st and cosine ct and its d is `d`
//! (q added to θ or d). Standard DH is Rot(z, θ) Trans(z, d) Trans(x, a) Rot(x, α); modified DH
//! is Rot(x, α) Trans(x, a) Rot(z, θ) Trans(z, d); multiplied out by hand.
inline Rigid dh_transform(DhConvention convention, const DhLink& l, double st, double ct, double d) {
    const double ca = l.cos_alpha, sa = l.sin_alpha;
    Rigid t;
    if (convention == DhConvention::standard) {
        t.r << ct, -st * ca, st * sa,
               st, ct * ca, -ct * sa,
               0, sa, ca;
        t.p << l.a * ct, l.a * st, d;
    } else {
        t.r << ct, -st, 0,
               st * ca, ct * ca, -sa,
               st * sa, ct * sa, ca;
        t.p << l.a, -sa * d, ca * d;
    }
    return t;
}

inline double theta_of(const DhLink& l, double q) { return l.theta_offset + (l.revolute ? q : 0.0); }
inline double d_of(const DhLink& l, double q) { return l.d + (l.revolute ? 0.0 : q); }

//! The transform a joint contributes at joint value q [rad or mm].
inline Rigid dh_transform(DhConvention convention, const DhLink& l, double q) {
    const double theta = theta_of(l, q);
    return dh_transform(convention, l, std::sin(theta), std::cos(theta), d_of(l, q));
}

//! a * b.
inline Rigid compose(const Rigid& a, const Rigid& b) { return {a.r * b.r, a.p + a.r * b.p}; }

inline Rigid rigid_of(const Eigen::Isometry3d& t) { return {t.linear(), t.translation()}; }

inline Eigen::Isometry3d isometry_of(const Rigid& t) {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = t.r;
    out.translation() = t.p;
    return out;
}

//! The links of a chain, at most kMaxChainJoints of them: no heap allocation.
struct DhLinks {
    DhConvention convention = DhConvention::standard;
    int count = 0;
    DhLink link[kMaxChainJoints];
    Rigid base, tool;
};

inline DhLinks dh_links(const SerialChain& chain) {
    DhLinks l;
    l.convention = chain.convention;
    // A chain of more joints fails chain_problem, and its q cannot hold them; at most the array's
    // worth is read, so that such a chain gives a wrong pose instead of overwriting the stack.
    l.count = std::min(static_cast<int>(chain.joints.size()), kMaxChainJoints);
    for (int i = 0; i < l.count; ++i) l.link[i] = dh_link(chain.joints[static_cast<size_t>(i)]);
    l.base = rigid_of(chain.base);
    l.tool = rigid_of(chain.tool);
    return l;
}

//! A model's links (model.hpp: the same fields as a chain's, without building one, so no heap
//! allocation): its convention, its joints' rows and types, its base and tool offsets.
inline DhLinks dh_links(const Model& model) {
    DhLinks l;
    l.convention = model.convention;
    l.count = std::min(static_cast<int>(model.joints.size()), kMaxChainJoints);
    for (int i = 0; i < l.count; ++i) {
        const Joint& j = model.joints[static_cast<size_t>(i)];
        l.link[i] = {std::cos(j.dh.alpha), std::sin(j.dh.alpha), j.dh.a, j.dh.d, j.dh.theta_offset,
                     j.type == JointType::revolute};
    }
    l.base = rigid_of(tool_transform(model.base));
    l.tool = rigid_of(tool_transform(model.tool));
    return l;
}

//! The tool pose at q, and the geometric Jacobian when `jacobian` is not null (chain.hpp's
//! ChainJacobian: the axis each joint moves about or along, and a point on it, in the world
//! frame: for standard DH the z axis of the frame before the joint; for modified DH the joint's
//! own frame, whose z axis Rot(z, θ) and Trans(z, d) leave in place).
inline Rigid walk(const DhLinks& l, const ChainVector& q, ChainJacobian* jacobian) {
    // Every joint's sine and cosine at once, over the vector lanes of fast_trig.hpp.
    fast::Vec8 theta{}, st, ct;
    for (int i = 0; i < l.count; ++i) theta[i] = theta_of(l.link[i], q[i]);
    fast::sincos_lanes(theta, st, ct);
    Eigen::Matrix<double, 3, kMaxChainJoints> axes, points;
    Rigid before = l.base;
    const bool standard = l.convention == DhConvention::standard;
    for (int i = 0; i < l.count; ++i) {
        const Rigid after = compose(before, dh_transform(l.convention, l.link[i], st[i], ct[i], d_of(l.link[i], q[i])));
        const Rigid& axis_frame = standard ? before : after;
        axes.col(i) = axis_frame.r.col(2);
        points.col(i) = axis_frame.p;
        before = after;
    }
    const Rigid tool = compose(before, l.tool);
    if (!jacobian) return tool;
    jacobian->resize(6, l.count);
    for (int i = 0; i < l.count; ++i) {
        const Eigen::Vector3d z = axes.col(i);
        if (l.link[i].revolute) {
            jacobian->block<3, 1>(0, i) = z.cross(tool.p - points.col(i));
            jacobian->block<3, 1>(3, i) = z;
        } else {
            jacobian->block<3, 1>(0, i) = z;
            jacobian->block<3, 1>(3, i).setZero();
        }
    }
    return tool;
}

}  // namespace arm::detail
