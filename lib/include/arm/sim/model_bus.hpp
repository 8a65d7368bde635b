// The simulated bus of an arm model: its servos or DC joint controllers.
#pragma once

#include <memory>
#include <string>

#include "arm/model/model.hpp"
#include "arm/sim/bus.hpp"

namespace arm::sim {

// ---- the model's bus --------------------------------------------------------------------

//! The devices of a model on a bus: one Rx64Servo per servo id (joints, tandem pairs and the
//! gripper) at the joint-zero position for a Protocol 1.0 model; for a Protocol 2.0 model each
//! servo's registry model (Actuator.servo) at its id, as make_servo_bus makes them; for a DC model, one joint
//! controller per id running the firmware core, when it is linked (otherwise nullptr and
//! `error` says so).
std::unique_ptr<Bus> make_model_bus(const Model& model, const BusOptions& options, std::string& error);

//! Whether the DC joint-controller simulation (the firmware core) is built in.
bool dc_simulation_available();

}  // namespace arm::sim
