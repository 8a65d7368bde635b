#include "arm/kinematics/chain.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>

#include "kinematics/dh_transform.hpp"

namespace arm {

namespace {

bool finite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

}  // namespace

std::optional<std::string> chain_problem(const SerialChain& chain) {
    const size_t n = chain.joints.size();
    if (n < 1 || n > static_cast<size_t>(kMaxChainJoints))
        return fmt::format("a chain has 1 to {} joints, not {}", kMaxChainJoints, n);
    for (size_t i = 0; i < n; ++i) {
        const ChainJoint& j = chain.joints[i];
        const DhRow& dh = j.dh;
        if (!std::isfinite(dh.alpha) || !std::isfinite(dh.a) || !std::isfinite(dh.d) ||
            !std::isfinite(dh.theta_offset))
            return fmt::format("joint {} ({}): a DH parameter is not finite", i + 1, j.name);
        if (!std::isfinite(j.min) || !std::isfinite(j.max) || !(j.min <= j.max))
            return fmt::format("joint {} ({}): limits {} .. {} are not a finite range", i + 1, j.name,
                               j.min, j.max);
        if (!std::isfinite(j.max_velocity) || j.max_velocity < 0)
            return fmt::format("joint {} ({}): max velocity {} is not a finite number >= 0", i + 1,
                               j.name, j.max_velocity);
    }
    if (!finite(chain.base) || !finite(chain.tool)) return std::string("the base or tool transform is not finite");
    return std::nullopt;
}

Eigen::Isometry3d chain_fk(const SerialChain& chain, const ChainVector& q) {
    return detail::isometry_of(detail::walk(detail::dh_links(chain), q, nullptr));
}

void chain_frames(const SerialChain& chain, const ChainVector& q,
                  std::vector<Eigen::Isometry3d>& frames) {
    frames.clear();
    const detail::DhLinks links = detail::dh_links(chain);
    detail::Rigid t = links.base;
    for (int i = 0; i < links.count; ++i) {
        t = detail::compose(t, detail::dh_transform(links.convention, links.link[i], q[i]));
        frames.push_back(detail::isometry_of(t));
    }
    frames.push_back(detail::isometry_of(detail::compose(t, links.tool)));
}

ChainJacobian chain_jacobian(const SerialChain& chain, const ChainVector& q,
                             Eigen::Isometry3d* pose) {
    ChainJacobian jacobian;
    const detail::Rigid tool = detail::walk(detail::dh_links(chain), q, &jacobian);
    if (pose) *pose = detail::isometry_of(tool);
    return jacobian;
}

double manipulability(const ChainJacobian& jacobian, int rows) {
    // sqrt(det(J Jᵀ)) is the product of J's singular values when J has at least as many
    // columns as rows, and 0 otherwise. From the SVD rather than the determinant: with lengths
    // in mm the determinant's rounding (~1e-16 of 1e17) would hide a singularity.
    if (jacobian.cols() < rows) return 0.0;
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxChainJoints>;
    const Rows j = jacobian.topRows(rows);
    return Eigen::JacobiSVD<Rows>(j).singularValues().prod();
}

Eigen::Isometry3d tool_transform(const FrameOffset& tool) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = tool.xyz;
    t.linear() = (Eigen::AngleAxisd(tool.rpy.z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(tool.rpy.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(tool.rpy.x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return t;
}

SerialChain chain_of_model(const Model& model) {
    SerialChain chain;
    chain.convention = model.convention;
    chain.base = tool_transform(model.base);
    chain.tool = tool_transform(model.tool);
    for (const Joint& j : model.joints) {
        ChainJoint c;
        c.name = j.name;
        c.type = j.type;
        c.dh = j.dh;
        c.min = j.min;
        c.max = j.max;
        c.max_velocity = j.max_speed;
        chain.joints.push_back(c);
    }
    return chain;
}

FrameOffset offset_of_transform(const Eigen::Isometry3d& t) {
    // R = Rz(yaw) Ry(pitch) Rx(roll): R20 = -sin(pitch), R00 = cos(yaw) cos(pitch), R10 = sin(yaw)
    // cos(pitch), R21 = cos(pitch) sin(roll), R22 = cos(pitch) cos(roll).
    const Eigen::Matrix3d r = t.linear();
    FrameOffset o;
    o.xyz = t.translation();
    const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
    o.rpy.y() = std::atan2(-r(2, 0), cos_pitch);
    if (cos_pitch > 1e-12) {
        o.rpy.z() = std::atan2(r(1, 0), r(0, 0));
        o.rpy.x() = std::atan2(r(2, 1), r(2, 2));
    } else {
        // Pitch ±90 deg: only roll ∓ yaw is fixed, so yaw is taken 0; then R = Ry(pitch) Rx(roll),
        // whose middle row is (0, cos(roll), -sin(roll)).
        o.rpy.z() = 0;
        o.rpy.x() = std::atan2(-r(1, 2), r(1, 1));
    }
    return o;
}

Model model_of_chain(const SerialChain& chain, std::string name, std::string description) {
    Model m;
    m.name = std::move(name);
    m.description = std::move(description);
    m.protocol = Protocol::none;
    m.has_gripper = false;
    m.convention = chain.convention;
    m.base = offset_of_transform(chain.base);
    m.tool = offset_of_transform(chain.tool);
    for (const ChainJoint& c : chain.joints) {
        Joint j;
        j.name = c.name;
        j.type = c.type;
        j.dh = c.dh;
        j.min = c.min;
        j.max = c.max;
        j.max_speed = c.max_velocity;
        m.joints.push_back(j);
    }
    return m;
}

}  // namespace arm
