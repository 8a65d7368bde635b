// What arm-record reads: the joints of an arm model (each joint's first bus device, its raw
// position turned into the joint value by the model's actuator: raw = zero_units + direction *
// units_per_degree * angle) or registry servos without an arm (each servo one value, its
// present_position in the registry's unit, degrees). The servos a sample reads are the
// PositionReader's; every servo the arm has (a tandem joint's partner, the gripper) is what
// --teach switches the torque of.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "arm/model/model.hpp"
#include "arm/monitor/position_reader.hpp"
#include "arm/registry/servo_model.hpp"
#include "arm/transport/servo_setup.hpp"

namespace arm::monitor {

//! One recorded value: the servo it is read from (an index into JointSource::read) and how its
//! raw position becomes the value.
struct RecordedJoint {
    size_t servo = 0;
    //! The arm's actuator and device of the joint; nullopt for a servo without an arm, whose
    //! value is present_position in its registry unit.
    std::optional<Actuator> actuator;
    BusDevice device;
};

struct JointSource {
    std::vector<setup::Servo> read;   //!< the servos a sample reads, one per joint
    std::vector<setup::Servo> all;    //!< every servo of the arm, in id order (--teach)
    std::vector<RecordedJoint> joints;
};

//! The joints of `model` (Protocol 1.0 or 2.0) on a line at `baud` [bit/s]; nullopt and `error`
//! when the model's joints are not Dynamixel servos of the registry (a DC arm, a kinematics-only
//! model).
std::optional<JointSource> model_joints(const Model& model, int baud, std::string& error);

//! Registry servos without an arm, one value each, in the order given.
struct IdServo {
    const registry::ServoModel* model = nullptr;
    int id = 1;
};
JointSource servo_joints(const std::vector<IdServo>& servos, int baud);

//! The joint values of a sample [rad, or mm for a prismatic joint]; nullopt when a joint's servo
//! gave no value (PositionSample::raw).
std::optional<std::vector<double>> joint_values(const JointSource& source, const PositionSample& sample);

}  // namespace arm::monitor
