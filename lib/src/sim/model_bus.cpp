// A model's simulated bus (sim.hpp, make_model_bus): which devices, with which ids, where.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "arm/sim/model_bus.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/rx64.hpp"
#include "arm/sim/servo_bus.hpp"
#include "sim/dc_joint.hpp"

namespace arm::sim {

namespace {

// The DC-Robot Arm has one serial link to all twelve controllers (thesis 2.2, Table 4.5: ARM 1
// is controllers 1-6, ARM 2 is 7-12), so a DC model's simulated bus also holds the other arm:
// the built-in partner of dc-arm / dc-arm-left, or for a model file the mirror-built copy on the
// other arm's ids, when those ids are free and valid.
std::optional<Model> other_dc_arm(const Model& model) {
    if (model.name == "dc-arm") return builtin_model("dc-arm-left");
    if (model.name == "dc-arm-left") return builtin_model("dc-arm");
    Model other = model;
    const int shift = model.arm_id == 1 ? 6 : -6;
    other.arm_id = model.arm_id == 1 ? 2 : 1;
    auto mirror = [&](Actuator& a) {
        for (BusDevice& d : a.devices) {
            d.id += shift;
            d.direction = -d.direction;
        }
    };
    for (Joint& j : other.joints) mirror(j.actuator);
    mirror(other.gripper.actuator);
    try {
        validate_model(other, model.name);
    } catch (const ModelError&) {
        return std::nullopt;
    }
    for (const Joint& j : other.joints)
        for (const BusDevice& d : j.actuator.devices)
            if (joint_of_device(model, d.id)) return std::nullopt;
    for (const BusDevice& d : other.gripper.actuator.devices)
        if (joint_of_device(model, d.id)) return std::nullopt;
    return other;
}

struct ModelDevice {
    const Actuator* actuator;
    const BusDevice* device;
    const DriveTrain* drive;
};

void collect_devices(const Model& model, std::vector<ModelDevice>& out) {
    for (const Joint& j : model.joints)
        for (const BusDevice& d : j.actuator.devices) out.push_back({&j.actuator, &d, &j.drive});
    for (const BusDevice& d : model.gripper.actuator.devices)
        out.push_back({&model.gripper.actuator, &d, &model.gripper.drive});
}

}  // namespace

std::unique_ptr<Bus> make_model_bus(const Model& model, const BusOptions& options, std::string& error) {
    auto bus = std::make_unique<Bus>(options);
    std::vector<ModelDevice> devices;
    collect_devices(model, devices);

    if (model.protocol == Protocol::dynamixel1) {
        for (const ModelDevice& d : devices) {
            // Every servo rests at the raw position of joint angle 0.
            const int raw = static_cast<int>(std::lround(angle_to_raw(*d.actuator, *d.device, 0.0)));
            bus->add_device(std::make_unique<Rx64Servo>(static_cast<std::uint8_t>(d.device->id), raw,
                                                        options.baud, options.timed));
        }
        return bus;
    }
    if (model.protocol == Protocol::dynamixel2) {
        // Each servo is its joint's registry model (Actuator.servo, checked when the model was
        // validated) at its id, resting in the middle of its span, its Baud Rate set for the line.
        std::vector<ServoGroup> groups;
        for (const ModelDevice& d : devices) {
            const registry::ServoModel* servo = registry::find_servo(d.actuator->servo);
            if (!servo) {
                error = fmt::format("servo {} has no registry model (a Protocol 2.0 model names each joint's "
                                    "servo: servo = \"XM430-W350\")",
                                    d.device->id);
                return nullptr;
            }
            groups.push_back({servo, {d.device->id}, 0});
        }
        return make_servo_bus(groups, options);
    }
    if (!dc_simulation_available()) {
        error = "the DC joint-controller simulation needs the firmware core (armfw_core), which "
                "this build does not include";
        return nullptr;
    }
    const std::optional<Model> other = other_dc_arm(model);
    if (other) collect_devices(*other, devices);
    for (const ModelDevice& c : devices) {
        auto dev = make_dc_controller(model, *c.actuator, *c.device, *c.drive, options, error);
        if (!dev) return nullptr;
        bus->add_device(std::move(dev));
    }
    return bus;
}

}  // namespace arm::sim
