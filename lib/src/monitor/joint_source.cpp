#include "arm/monitor/joint_source.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "arm/base/units.hpp"
#include "arm/registry/registry.hpp"

namespace arm::monitor {

namespace {

// An actuator that names no servo on a Protocol 1.0 arm is the thesis arm's RX-64 (model.hpp's
// Protocol::dynamixel1; the simulated bus of such a model is RX-64s, sim/model_bus.hpp).
constexpr const char* kUnnamedProtocol1Servo = "RX-64";

const registry::ServoModel* servo_of(const Model& model, const Actuator& a) {
    if (!a.servo.empty()) return registry::find_servo(a.servo);
    return model.protocol == Protocol::dynamixel1 ? registry::find_servo(kUnnamedProtocol1Servo) : nullptr;
}

setup::Servo bus_servo(const registry::ServoModel& m, int id, int baud) {
    setup::Servo s;
    s.id = id;
    s.protocol = m.protocol;
    s.baud = baud;
    s.model_number = m.model_number;
    s.model = &m;
    return s;
}

}  // namespace

std::optional<JointSource> model_joints(const Model& model, int baud, std::string& error) {
    if (model.protocol != Protocol::dynamixel1 && model.protocol != Protocol::dynamixel2) {
        error = fmt::format("{}: its joints are no Dynamixel servos; arm-record reads Protocol 1.0 and 2.0 arms",
                            model.name);
        return std::nullopt;
    }
    JointSource src;
    const auto add_all = [&](const Actuator& a, const registry::ServoModel& m) {
        for (const BusDevice& d : a.devices) src.all.push_back(bus_servo(m, d.id, baud));
    };
    for (size_t j = 0; j < model.joints.size(); ++j) {
        const Actuator& a = model.joints[j].actuator;
        const registry::ServoModel* m = servo_of(model, a);
        if (!m || a.devices.empty()) {
            error = fmt::format("{}: joint {} names no servo of the registry (actuator.servo)", model.name, j + 1);
            return std::nullopt;
        }
        // A tandem pair turns together: its first servo tells the joint's angle.
        src.joints.push_back({src.read.size(), a, a.devices.front()});
        src.read.push_back(bus_servo(*m, a.devices.front().id, baud));
        add_all(a, *m);
    }
    if (model.has_gripper)
        if (const registry::ServoModel* m = servo_of(model, model.gripper.actuator)) add_all(model.gripper.actuator, *m);
    std::sort(src.all.begin(), src.all.end(), [](const setup::Servo& a, const setup::Servo& b) { return a.id < b.id; });
    return src;
}

JointSource servo_joints(const std::vector<IdServo>& servos, int baud) {
    JointSource src;
    for (const IdServo& s : servos) {
        src.joints.push_back({src.read.size(), std::nullopt, BusDevice{s.id, +1}});
        src.read.push_back(bus_servo(*s.model, s.id, baud));
    }
    src.all = src.read;
    return src;
}

std::optional<std::vector<double>> joint_values(const JointSource& source, const PositionSample& sample) {
    std::vector<double> q;
    q.reserve(source.joints.size());
    for (const RecordedJoint& j : source.joints) {
        const std::optional<int64_t>& raw = sample.raw[j.servo];
        if (!raw) return std::nullopt;
        if (j.actuator) {
            q.push_back(raw_to_angle(*j.actuator, j.device, static_cast<double>(*raw)));
            continue;
        }
        const registry::ServoModel& m = *source.read[j.servo].model;
        const registry::Register& reg = *m.find("present_position");
        q.push_back(deg_to_rad(registry::physical_value(m, reg, registry::signed_number(reg, *raw)).value_or(0)));
    }
    return q;
}

}  // namespace arm::monitor
