// Finding a simulated Dynamixel servo on a bus by its id, whichever protocol it speaks: what the
// hand (hand.hpp) and the joint probe (joint_probe.hpp) reach the servos by.
#pragma once

#include "arm/registry/servo_model.hpp"
#include "arm/sim/bus.hpp"
#include "arm/sim/dxl1_servo.hpp"
#include "arm/sim/dxl2_servo.hpp"

namespace arm::sim {

//! A servo of the bus: one of dxl1 / dxl2 set, and its registry model; all null when none.
struct ServoOnBus {
    Dxl1Servo* dxl1 = nullptr;
    Dxl2Servo* dxl2 = nullptr;
    const registry::ServoModel* model = nullptr;
};

//! The simulated Dynamixel servo that answers to `id` alone now; all null when there is none (or
//! the device there is no Dynamixel servo: a DC joint controller).
ServoOnBus servo_on_bus(Bus& bus, int id);

}  // namespace arm::sim
