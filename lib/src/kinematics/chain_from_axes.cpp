#include "arm/kinematics/chain_from_axes.hpp"

#include <cmath>

namespace arm {

namespace {

// Lines closer than this to parallel or to meeting are treated as such. Lengths in mm: 1e-9 mm
// and 1e-12 rad are far below any description's precision and far above rounding.
constexpr double kParallel = 1e-12;  // |z1 x z2| [sin of the angle]
constexpr double kMeeting = 1e-9;    // [mm]

struct Frame {
    Eigen::Vector3d origin, x, z;
};

Eigen::Vector3d project_onto_line(const Eigen::Vector3d& point, const Eigen::Vector3d& on, const Eigen::Vector3d& z) {
    return on + z * z.dot(point - on);
}

// Any unit vector perpendicular to unit z, preferring `hint`'s perpendicular part.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& z, const Eigen::Vector3d& hint) {
    Eigen::Vector3d x = hint - z * z.dot(hint);
    if (x.norm() > 1e-9) return x.normalized();
    x = z.unitOrthogonal();
    return x;
}

// Frame i on axis (p1, z1), its x axis along the common normal towards axis (p2, z2); `near` is
// the point of axis 1 to use when the normal is not unique (parallel axes), `hint` the x to keep
// when the axes coincide. `foot2` is where the normal meets axis 2.
Frame frame_towards(const Eigen::Vector3d& p1, const Eigen::Vector3d& z1, const Eigen::Vector3d& p2,
                    const Eigen::Vector3d& z2, const Eigen::Vector3d& near, const Eigen::Vector3d& hint,
                    Eigen::Vector3d& foot2) {
    const Eigen::Vector3d c = z1.cross(z2);
    Frame f;
    f.z = z1;
    if (c.norm() > kParallel) {
        // The closest points of the two lines (p1 + t1 z1, p2 + t2 z2).
        const Eigen::Vector3d w = p1 - p2;
        const double b = z1.dot(z2), d = z1.dot(w), e = z2.dot(w), denom = 1 - b * b;
        f.origin = p1 + z1 * ((b * e - d) / denom);
        foot2 = p2 + z2 * ((e - b * d) / denom);
        const Eigen::Vector3d normal = foot2 - f.origin;
        f.x = normal.norm() > kMeeting ? Eigen::Vector3d(normal.normalized()) : Eigen::Vector3d(c.normalized());
        return f;
    }
    f.origin = project_onto_line(near, p1, z1);
    foot2 = project_onto_line(f.origin, p2, z2);
    const Eigen::Vector3d normal = foot2 - f.origin;
    f.x = normal.norm() > kMeeting ? Eigen::Vector3d(normal.normalized()) : perpendicular(z1, hint);
    return f;
}

// The last frame: on the last axis, nearest the tool's origin, x towards it (else the tool's x).
Frame last_frame(const AxisJoint& a, const Eigen::Vector3d& z, const Eigen::Vector3d& near,
                 const Eigen::Isometry3d& tool) {
    Frame f;
    f.z = z;
    f.origin = project_onto_line(near, a.point, z);
    f.x = perpendicular(z, tool.translation() - f.origin);
    if ((tool.translation() - f.origin).cross(z).norm() <= kMeeting) f.x = perpendicular(z, tool.linear().col(0));
    return f;
}

Eigen::Isometry3d isometry(const Frame& f) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear().col(0) = f.x;
    t.linear().col(1) = f.z.cross(f.x);
    t.linear().col(2) = f.z;
    t.translation() = f.origin;
    return t;
}

// The modified-DH row taking frame `before` (x along the common normal to `after`'s z, meeting
// that axis at `foot`) to frame `after`.
DhRow row_between(const Frame& before, const Frame& after, const Eigen::Vector3d& foot) {
    DhRow r;
    r.alpha = std::atan2(before.z.cross(after.z).dot(before.x), before.z.dot(after.z));
    r.a = (foot - before.origin).dot(before.x);
    r.d = (after.origin - foot).dot(after.z);
    r.theta_offset = std::atan2(before.x.cross(after.x).dot(after.z), before.x.dot(after.x));
    return r;
}

}  // namespace

SerialChain chain_from_axes(const std::vector<AxisJoint>& axes, const Eigen::Isometry3d& tool_at_zero) {
    SerialChain chain;
    chain.convention = DhConvention::modified;
    const size_t n = axes.size();
    std::vector<Frame> frames(n);
    std::vector<Eigen::Vector3d> feet(n);  // feet[i]: where frame i's x meets axis i + 1
    Eigen::Vector3d near = n ? axes[0].point : Eigen::Vector3d::Zero();
    Eigen::Vector3d hint = tool_at_zero.linear().col(0);
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d z = axes[i].direction.normalized();
        if (i + 1 < n)
            frames[i] = frame_towards(axes[i].point, z, axes[i + 1].point, axes[i + 1].direction.normalized(),
                                      near, hint, feet[i]);
        else
            frames[i] = last_frame(axes[i], z, near, tool_at_zero);
        near = feet[i];  // the next origin where this normal meets its axis: d = 0 when free
        hint = frames[i].x;
    }
    for (size_t i = 0; i < n; ++i) {
        ChainJoint j = axes[i].joint;
        j.dh = i == 0 ? DhRow{0, 0, 0, 0} : row_between(frames[i - 1], frames[i], feet[i - 1]);
        chain.joints.push_back(j);
    }
    if (n) {
        chain.base = isometry(frames[0]);
        chain.tool = isometry(frames[n - 1]).inverse() * tool_at_zero;
    } else {
        chain.tool = tool_at_zero;
    }
    return chain;
}

}  // namespace arm
