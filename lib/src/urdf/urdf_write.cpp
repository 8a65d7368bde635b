#include "arm/urdf/urdf_write.hpp"

#include <fmt/format.h>

#include <set>
#include <vector>

#include "arm/base/xml_text.hpp"

namespace arm {

namespace {

constexpr double kMetrePerMm = 1e-3;
// Every link is drawn and weighed as a solid aluminium cylinder of this radius from its joint to
// the next: 30 mm is the size of a small arm's links (UR5's forearm is about 75 mm across), and
// aluminium's density gives masses of the order of the real arms' (UR5's 425 mm upper arm: 3.2 kg).
constexpr double kLinkRadiusM = 0.03;
constexpr double kDensityKgPerM3 = 2700;

// A DH transform split at the joint's motion: T(q) = before * motion(q) * after.
struct Split {
    Eigen::Isometry3d before = Eigen::Isometry3d::Identity(), after = Eigen::Isometry3d::Identity();
};

Split split(DhConvention convention, const ChainJoint& j) {
    Split s;
    if (convention == DhConvention::modified) {
        s.before.rotate(Eigen::AngleAxisd(j.dh.alpha, Eigen::Vector3d::UnitX()));
        s.before.translate(Eigen::Vector3d(j.dh.a, 0, 0));
    }
    // Rot(z, θ offset) Trans(z, d) commutes with the motion about or along the same z axis.
    s.before.rotate(Eigen::AngleAxisd(j.dh.theta_offset, Eigen::Vector3d::UnitZ()));
    s.before.translate(Eigen::Vector3d(0, 0, j.dh.d));
    if (convention == DhConvention::standard) {
        s.after.translate(Eigen::Vector3d(j.dh.a, 0, 0));
        s.after.rotate(Eigen::AngleAxisd(j.dh.alpha, Eigen::Vector3d::UnitX()));
    }
    return s;
}

// xyz [m] and rpy [rad] of a transform in mm (URDF's R = Rz(yaw) Ry(pitch) Rx(roll)).
std::string origin(const Eigen::Isometry3d& t) {
    const Eigen::Vector3d p = kMetrePerMm * t.translation();
    const Eigen::Vector3d ypr = t.linear().eulerAngles(2, 1, 0);
    return fmt::format(R"(<origin xyz="{} {} {}" rpy="{} {} {}"/>)", p.x(), p.y(), p.z(), ypr[2], ypr[1], ypr[0]);
}

// A link drawn and weighed as the cylinder from its frame's origin to `next` [mm], at least as
// long as it is wide (a link between coinciding joints is a short stub).
std::string cylinder_link(const std::string& name, const Eigen::Vector3d& next, bool weighed) {
    const double length = kMetrePerMm * next.norm();
    const double drawn = std::max(length, 2 * kLinkRadiusM);
    const Eigen::Vector3d along = next.norm() > 0 ? Eigen::Vector3d(next.normalized()) : Eigen::Vector3d::UnitZ();
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    frame.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), along).toRotationMatrix();
    frame.translation() = next / 2;
    const std::string at = origin(frame);
    std::string out = fmt::format("  <link name=\"{}\">\n    <visual>{}<geometry><cylinder radius=\"{}\" length=\"{}\"/>"
                                  "</geometry></visual>\n",
                                  name, at, kLinkRadiusM, drawn);
    if (weighed) {
        const double r2 = kLinkRadiusM * kLinkRadiusM;
        const double mass = kDensityKgPerM3 * kPi * r2 * drawn;
        const double across = mass * (3 * r2 + drawn * drawn) / 12, axial = mass * r2 / 2;  // [kg m²]
        out += fmt::format("    <inertial>{}<mass value=\"{}\"/><inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" "
                           "iyz=\"0\" izz=\"{}\"/></inertial>\n",
                           at, mass, across, across, axial);
    }
    return out + "  </link>\n";
}

std::string joint_element(const std::string& name, const ChainJoint& j, const std::string& parent,
                          const std::string& child, const Eigen::Isometry3d& at) {
    const bool prismatic = j.type == JointType::prismatic;
    const double scale = prismatic ? kMetrePerMm : 1.0;  // limits and velocity to m, m/s
    // The chain knows no torques or forces: effort 0 says "not given", as max_velocity 0 does.
    return fmt::format("  <joint name=\"{}\" type=\"{}\">\n    <parent link=\"{}\"/><child link=\"{}\"/>\n    {}\n"
                       "    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"{}\" upper=\"{}\" velocity=\"{}\" effort=\"0\"/>\n"
                       "  </joint>\n",
                       xml_escaped(name), prismatic ? "prismatic" : "revolute", parent, child, origin(at),
                       scale * j.min, scale * j.max, scale * j.max_velocity);
}

}  // namespace

std::vector<std::string> urdf_joint_names(const SerialChain& chain) {
    std::vector<std::string> names;
    std::set<std::string> seen{"tool_joint"};  // the fixed joint to the tool
    for (const ChainJoint& j : chain.joints)
        if (!j.name.empty() && seen.insert(j.name).second) names.push_back(j.name);
    if (names.size() == chain.joints.size()) return names;
    names.clear();
    for (size_t i = 0; i < chain.joints.size(); ++i) names.push_back(fmt::format("joint_{}", i + 1));
    return names;
}

std::string urdf_of_chain(const SerialChain& chain, std::string_view robot_name, std::string_view elements) {
    const size_t n = chain.joints.size();
    // origins[i]: joint i's frame in its parent link's frame; origins[n]: the tool's.
    std::vector<Eigen::Isometry3d> origins;
    Eigen::Isometry3d carried = chain.base;
    for (const ChainJoint& j : chain.joints) {
        const Split s = split(chain.convention, j);
        origins.push_back(carried * s.before);
        carried = s.after;
    }
    origins.push_back(carried * chain.tool);
    const std::vector<std::string> names = urdf_joint_names(chain);
    std::string out = fmt::format("<?xml version=\"1.0\"?>\n<!-- written by armkit (urdf_of_chain): lengths in m, "
                                  "angles in rad -->\n<robot name=\"{}\">\n",
                                  xml_escaped(robot_name));
    out += cylinder_link("base_link", origins[0].translation(), false);  // KDL takes no root inertia
    for (size_t i = 0; i < n; ++i) {
        const std::string parent = i == 0 ? "base_link" : fmt::format("link_{}", i), child = fmt::format("link_{}", i + 1);
        out += joint_element(names[i], chain.joints[i], parent, child, origins[i]);
        out += cylinder_link(child, origins[i + 1].translation(), true);
    }
    out += fmt::format("  <joint name=\"tool_joint\" type=\"fixed\">\n    <parent link=\"link_{}\"/><child link=\"tool\"/>\n"
                       "    {}\n  </joint>\n  <link name=\"tool\"/>\n",
                       n, origin(origins[n]));
    return out.append(elements).append("</robot>\n");
}

}  // namespace arm
