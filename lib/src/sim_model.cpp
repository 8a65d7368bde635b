// A model's simulated bus (sim.hpp, make_model_bus): which devices, with which ids, where.
#include <fmt/format.h>

#include <cmath>

#include "arm/sim.hpp"
#include "sim_dc.hpp"

namespace arm::sim {

std::unique_ptr<Bus> make_model_bus(const Model& model, const BusOptions& options, std::string& error) {
    auto bus = std::make_unique<Bus>(options);
    std::vector<std::pair<const Actuator*, const BusDevice*>> devices;
    for (const Joint& j : model.joints)
        for (const BusDevice& d : j.actuator.devices) devices.push_back({&j.actuator, &d});
    for (const BusDevice& d : model.gripper.actuator.devices) devices.push_back({&model.gripper.actuator, &d});

    if (model.protocol == Protocol::dynamixel1) {
        for (auto [act, dev] : devices) {
            // Every servo rests at the raw position of joint angle 0.
            const int raw = static_cast<int>(std::lround(angle_to_raw(*act, *dev, 0.0)));
            bus->add_device(std::make_unique<Rx64Servo>(static_cast<std::uint8_t>(dev->id), raw,
                                                        options.baud, options.timed));
        }
        return bus;
    }
    if (!dc_simulation_available()) {
        error = "the DC joint-controller simulation needs the firmware core (armfw_core), which "
                "this build does not include";
        return nullptr;
    }
    for (size_t i = 0; i < devices.size(); ++i) {
        const DriveTrain& drive = i < kJointCount ? model.joints[i].drive : model.gripper.drive;
        auto dev = make_dc_controller(model, *devices[i].first, *devices[i].second, drive, options, error);
        if (!dev) return nullptr;
        bus->add_device(std::move(dev));
    }
    return bus;
}

}  // namespace arm::sim
