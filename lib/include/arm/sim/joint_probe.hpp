// A model's joint values read straight off its simulated servos, not over the line: the arm's
// true joint history, which arm-bus-sim --trace writes so that a recording (arm-record, over the
// line) or a replay can be compared with what the simulated arm really did.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "arm/model/model.hpp"
#include "arm/sim/bus.hpp"
#include "arm/sim/servo_lookup.hpp"

namespace arm::sim {

class JointProbe {
public:
    //! The joints of `model` (Protocol 1.0 or 2.0) on `bus` (make_model_bus's): each joint's first
    //! device (a tandem pair turns together). nullopt and `error` when a joint's device is no
    //! simulated Dynamixel servo on the bus (a DC arm, a kinematics-only model).
    static std::optional<JointProbe> make(Bus& bus, const Model& model, std::string& error);
    //! Every joint's value now [rad, or mm for a prismatic joint], by the model's actuator
    //! (raw_to_angle): a Protocol 1.0 servo's exact shaft position as Present Position counts it (sub-unit; in
    //! multi-turn mode through its offset and divider), a 2.0 servo's Present Position.
    //! Call after the bus has run to the time wanted.
    std::vector<double> values() const;

private:
    struct Probe {
        ServoOnBus servo;
        Actuator actuator;
        BusDevice device;
    };
    std::vector<Probe> probes_;
};

}  // namespace arm::sim
