#include "arm/kinematics/fk.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include "kinematics/dh_transform.hpp"
#include "kinematics/fast_trig.hpp"
#include "kinematics/multiversion.hpp"

namespace arm {

namespace {

// The thesis's structure (Table 3.1: five revolute joints in standard DH, twists -90, 90, -90,
// 90, 0, every a = 0, d1 = d2 = d4 = 0, no base or tool offset; model.hpp's has_thesis_structure, whose
// d3, d5 > 0 the closed form does not need). Then Rot(x, -90°) Rot(z, θ) Rot(x, 90°) = Rot(y, θ) and the
// chain is R = Rz(θ1) Ry(θ2) Rz(θ3) Ry(θ4) Rz(θ5), p = d3 u + d5 a (docs/kinematics.md).
ARM_INLINE bool thesis_structure(const Model& m) {
    if (m.joints.size() != static_cast<size_t>(kThesisJointCount) ||
        m.convention != DhConvention::standard || !m.tool.xyz.isZero(0) || !m.tool.rpy.isZero(0) ||
        !m.base.xyz.isZero(0) || !m.base.rpy.isZero(0))
        return false;
    constexpr double kHalfPi = kPi / 2;
    const double alpha[kThesisJointCount] = {-kHalfPi, kHalfPi, -kHalfPi, kHalfPi, 0};
    // Branch-free, since FK runs it on every call (ten compare-and-jumps before): `off` collects
    // every failed test, and zero lengths are tested on the bits without the sign (-0 is zero).
    // A NaN twist fails.
    bool off = false;
    std::uint64_t length_bits = 0;
    for (int i = 0; i < kThesisJointCount; ++i) {
        const Joint& j = m.joints[static_cast<size_t>(i)];
        const DhRow& r = j.dh;
        off |= j.type != JointType::revolute;
        off |= !(std::abs(r.alpha - alpha[i]) <= 1e-15);
        length_bits |= std::bit_cast<std::uint64_t>(r.a) << 1;
        if (i == 0 || i == 1 || i == 3) length_bits |= std::bit_cast<std::uint64_t>(r.d) << 1;
    }
    return !off && length_bits == 0;
}

struct Trig {
    double c[kThesisJointCount], s[kThesisJointCount];
};
// The sines and cosines of the first n DH angles (n <= the lanes of V), in one pass over the
// lanes; the rest of t is left unset.
template <class V>
ARM_INLINE Trig trig(const Model& m, const JointVector& q, int n) {
    V th{}, s, c;
    for (int i = 0; i < n; ++i) th[i] = q[i] + m.joints[static_cast<size_t>(i)].dh.theta_offset;
    fast::sincos_lanes(th, s, c);
    Trig t;
    for (int i = 0; i < n; ++i) t.s[i] = s[i], t.c[i] = c[i];
    return t;
}

// Rz(θ1) Ry(θ2) v.
ARM_INLINE Eigen::Vector3d shoulder(const Trig& t, double vx, double vy, double vz) {
    const double x = t.c[1] * vx + t.s[1] * vz, z = -t.s[1] * vx + t.c[1] * vz;
    return {t.c[0] * x - t.s[0] * vy, t.s[0] * x + t.c[0] * vy, z};
}

}  // namespace

ARM_HOT_CLONES Eigen::Isometry3d forward_kinematics(const Model& model, const JointVector& q) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (thesis_structure(model)) {
        const Trig t = trig<fast::Vec8>(model, q, kThesisJointCount);
        const double c3 = t.c[2], s3 = t.s[2], c4 = t.c[3], s4 = t.s[3], c5 = t.c[4], s5 = t.s[4];
        // Columns of Rz(θ3) Ry(θ4) Rz(θ5), then turned by the shoulder.
        const double x0 = c4 * c5, x1 = s5, y0 = -c4 * s5, y1 = c5;
        T.linear().col(0) = shoulder(t, c3 * x0 - s3 * x1, s3 * x0 + c3 * x1, -s4 * c5);
        T.linear().col(1) = shoulder(t, c3 * y0 - s3 * y1, s3 * y0 + c3 * y1, s4 * s5);
        const Eigen::Vector3d a = shoulder(t, c3 * s4, s3 * s4, c4);
        T.linear().col(2) = a;
        T.translation() = model.joints[2].dh.d * shoulder(t, 0, 0, 1) + model.joints[4].dh.d * a;
        return T;
    }
    return detail::isometry_of(detail::walk(detail::dh_links(model), q, nullptr));
}

ARM_HOT_CLONES Eigen::Vector3d fk_position(const Model& model, const JointVector& q) {
    if (thesis_structure(model)) {
        // θ5 turns the tool about its own origin: four angles suffice.
        const Trig t = trig<fast::Vec4>(model, q, 4);
        const Eigen::Vector3d a = shoulder(t, t.c[2] * t.s[3], t.s[2] * t.s[3], t.c[3]);
        return model.joints[2].dh.d * shoulder(t, 0, 0, 1) + model.joints[4].dh.d * a;
    }
    return detail::walk(detail::dh_links(model), q, nullptr).p;
}

FrameOrigins frame_origins(const Model& model, const JointVector& q) {
    const detail::DhLinks links = detail::dh_links(model);
    FrameOrigins out;
    detail::Rigid t = links.base;
    out.point[0] = t.p;
    for (int i = 0; i < links.count; ++i) {
        t = detail::compose(t, detail::dh_transform(links.convention, links.link[i], q[i]));
        out.point[static_cast<size_t>(i + 1)] = t.p;
    }
    out.count = links.count + 1;
    if (!model.tool.xyz.isZero(0))
        out.point[static_cast<size_t>(out.count++)] = detail::compose(t, links.tool).p;
    return out;
}

}  // namespace arm
