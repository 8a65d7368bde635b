#include "arm/urdf/urdf_read.hpp"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <vector>

#include "arm/kinematics/chain_from_axes.hpp"
#include "arm/model/model.hpp"

namespace arm {

namespace {

constexpr double kMmPerMetre = 1000;

// urdfdom reports what it refuses through console_bridge; this keeps the first error for the
// ModelError instead of letting it reach stderr.
class KeepFirstError : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
    }
    std::string first;
};

urdf::ModelInterfaceSharedPtr parse(std::string_view xml, const std::string& origin) {
    KeepFirstError errors;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&errors);
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(std::string(xml));
    console_bridge::useOutputHandler(previous);
    if (!model)
        throw ModelError(origin, 0, "robot", fmt::format("not a URDF urdfdom accepts: {}",
                                                         errors.first.empty() ? "no reason given" : errors.first));
    return model;
}

Eigen::Isometry3d pose_mm(const urdf::Pose& p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
    t.translation() = kMmPerMetre * Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    return t;
}

// The joints from the base link down to the tip link, in that order.
std::vector<urdf::JointConstSharedPtr> path(const urdf::ModelInterface& model, const std::string& base,
                                            const std::string& tip, const std::string& origin) {
    for (const std::string* name : {&base, &tip})
        if (!model.getLink(*name))
            throw ModelError(origin, 0, *name, fmt::format("robot '{}' has no link named '{}'", model.getName(), *name));
    std::vector<urdf::JointConstSharedPtr> joints;
    for (urdf::LinkConstSharedPtr link = model.getLink(tip); link->name != base; link = link->getParent()) {
        if (!link->parent_joint)
            throw ModelError(origin, 0, tip, fmt::format("link '{}' is not below link '{}'", tip, base));
        joints.push_back(link->parent_joint);
    }
    std::reverse(joints.begin(), joints.end());
    return joints;
}

// A moving URDF joint's type, limits and velocity in the chain's units.
ChainJoint chain_joint(const urdf::Joint& j, const std::string& origin) {
    ChainJoint c;
    c.name = j.name;
    c.type = j.type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
    const double scale = c.type == JointType::prismatic ? kMmPerMetre : 1.0;
    if (j.type == urdf::Joint::CONTINUOUS) {
        c.min = -kContinuousJointRange;
        c.max = kContinuousJointRange;
    } else if (j.limits) {
        c.min = scale * j.limits->lower;
        c.max = scale * j.limits->upper;
    }
    if (j.limits) c.max_velocity = scale * j.limits->velocity;
    if (!(c.min <= c.max))
        throw ModelError(origin, 0, j.name, fmt::format("joint '{}': lower limit {} is above upper limit {}", j.name,
                                                        j.limits->lower, j.limits->upper));
    return c;
}

void check_joint(const urdf::Joint& j, const std::string& origin) {
    const char* refused = j.type == urdf::Joint::FLOATING ? "floating"
                          : j.type == urdf::Joint::PLANAR ? "planar"
                          : j.type == urdf::Joint::UNKNOWN ? "of unknown type"
                                                           : nullptr;
    if (refused)
        throw ModelError(origin, 0, j.name, fmt::format("joint '{}' is {}: a serial chain takes revolute, "
                                                        "continuous, prismatic and fixed joints", j.name, refused));
    if (j.mimic)
        throw ModelError(origin, 0, j.name, fmt::format("joint '{}' mimics joint '{}': a serial chain's joints "
                                                        "move independently", j.name, j.mimic->joint_name));
}

}  // namespace

SerialChain chain_from_urdf(std::string_view xml, const std::string& base_link, const std::string& tip_link,
                            const std::string& origin) {
    const urdf::ModelInterfaceSharedPtr model = parse(xml, origin);
    std::vector<AxisJoint> axes;
    Eigen::Isometry3d at_zero = Eigen::Isometry3d::Identity();  // the walked link in the base link's frame
    for (const urdf::JointConstSharedPtr& j : path(*model, base_link, tip_link, origin)) {
        check_joint(*j, origin);
        at_zero = at_zero * pose_mm(j->parent_to_joint_origin_transform);
        if (j->type == urdf::Joint::FIXED) continue;
        const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
        if (!(axis.norm() > 0) || !axis.allFinite())
            throw ModelError(origin, 0, j->name, fmt::format("joint '{}': its axis is zero", j->name));
        AxisJoint a;
        a.joint = chain_joint(*j, origin);
        a.point = at_zero.translation();
        a.direction = at_zero.linear() * axis.normalized();
        axes.push_back(a);
    }
    if (axes.empty() || axes.size() > static_cast<size_t>(kMaxChainJoints))
        throw ModelError(origin, 0, tip_link, fmt::format("{} moving joints from '{}' to '{}': a chain has 1 to {}",
                                                          axes.size(), base_link, tip_link, kMaxChainJoints));
    SerialChain chain = chain_from_axes(axes, at_zero);
    if (auto problem = chain_problem(chain)) throw ModelError(origin, 0, tip_link, *problem);
    return chain;
}

UrdfLinks urdf_links(std::string_view xml, const std::string& origin) {
    const urdf::ModelInterfaceSharedPtr model = parse(xml, origin);
    UrdfLinks links;
    if (const urdf::LinkConstSharedPtr root = model->getRoot()) links.root = root->name;
    for (const auto& [name, link] : model->links_)
        if (link->child_joints.empty()) links.leaves.push_back(name);
    std::sort(links.leaves.begin(), links.leaves.end());
    return links;
}

}  // namespace arm
