#include "arm/sim/joint_probe.hpp"

#include <fmt/format.h>

namespace arm::sim {

std::optional<JointProbe> JointProbe::make(Bus& bus, const Model& model, std::string& error) {
    JointProbe p;
    for (size_t j = 0; j < model.joints.size(); ++j) {
        const Actuator& a = model.joints[j].actuator;
        const ServoOnBus s = a.devices.empty() ? ServoOnBus{} : servo_on_bus(bus, a.devices.front().id);
        if (!s.model) {
            error = fmt::format("{}: joint {} has no simulated Dynamixel servo on the bus{}", model.name, j + 1,
                                a.devices.empty() ? " (no device)" : fmt::format(" at id {}", a.devices.front().id));
            return std::nullopt;
        }
        p.probes_.push_back({s, a, a.devices.front()});
    }
    return p;
}

std::vector<double> JointProbe::values() const {
    std::vector<double> q;
    q.reserve(probes_.size());
    for (const Probe& p : probes_) {
        const double raw = p.servo.dxl1 ? p.servo.dxl1->present_exact()
                                        : static_cast<double>(p.servo.dxl2->value("present_position"));
        q.push_back(raw_to_angle(p.actuator, p.device, raw));
    }
    return q;
}

}  // namespace arm::sim
