#include "arm/urdf/ros2_control.hpp"

#include <fmt/format.h>

#include "arm/base/xml_text.hpp"

namespace arm {

namespace {

// The raw position a servo reads as 0 rad in DynamixelWorkbench: the middle of its range (2048
// of 0..4095 for the X series, 512 of 0..1023 for the RX-64).
double servo_centre(const Actuator& a) { return (a.raw_min + a.raw_max + 1) / 2.0; }

std::string joint_problem(const Model& model, size_t j) {
    const Joint& joint = model.joints[j];
    const Actuator& a = joint.actuator;
    const std::string which = fmt::format("joint {} ({}) of model {}", j + 1, joint.name, model.name);
    if (joint.type == JointType::prismatic) return which + " is prismatic; the plugin drives servos as revolute joints";
    if (a.devices.size() != 1)
        return fmt::format("{} is driven by {} servos in tandem; the plugin drives one servo a joint, and commanding "
                           "one of them would strain it against the other",
                           which, a.devices.size());
    if (a.devices[0].direction != 1)
        return fmt::format("{}: servo {} is mounted mirrored (direction {}); the plugin reads angles in the servo's "
                           "own sense",
                           which, a.devices[0].id, a.devices[0].direction);
    if (a.zero_units != servo_centre(a))
        return fmt::format("{}: servo {} is at 0 deg at raw {}, the plugin at its centre {}", which, a.devices[0].id,
                           a.zero_units, servo_centre(a));
    return {};
}

}  // namespace

std::string ros2_control_problem(const Model& model) {
    if (model.protocol != Protocol::dynamixel1 && model.protocol != Protocol::dynamixel2)
        return fmt::format("model {} has no Dynamixel servos (protocol {}), which a ros2_control block names",
                           model.name, to_string(model.protocol));
    for (size_t j = 0; j < model.joints.size(); ++j)
        if (std::string why = joint_problem(model, j); !why.empty()) return why;
    return {};
}

std::string ros2_control_xml(const Model& model, const std::vector<std::string>& joint_names, std::string_view port) {
    if (!ros2_control_problem(model).empty()) return {};
    std::string out = fmt::format("  <!-- Dynamixel Protocol {} servos at {} bit/s -->\n"
                                  "  <ros2_control name=\"{}\" type=\"system\">\n    <hardware>\n"
                                  "      <plugin>{}</plugin>\n      <param name=\"port_name\">{}</param>\n"
                                  "      <param name=\"baud_rate\">{}</param>\n    </hardware>\n",
                                  model.protocol == Protocol::dynamixel1 ? "1.0" : "2.0", model.serial.baud,
                                  xml_escaped(model.name), kRos2DynamixelPlugin,
                                  xml_escaped(port), model.serial.baud);
    for (size_t j = 0; j < model.joints.size() && j < joint_names.size(); ++j)
        out += fmt::format("    <joint name=\"{}\">\n      <param name=\"id\">{}</param>\n"
                           "      <command_interface name=\"position\"/>\n      <state_interface name=\"position\"/>\n"
                           "      <state_interface name=\"velocity\"/>\n    </joint>\n",
                           xml_escaped(joint_names[j]), model.joints[j].actuator.devices.front().id);
    return out + "  </ros2_control>\n";
}

}  // namespace arm
