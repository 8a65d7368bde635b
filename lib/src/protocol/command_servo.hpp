// The raw-command encoders that name registers from a registry servo (no arm): Protocol 2.0
// (command_dxl2.cpp) and Protocol 1.0 (command_servo.cpp). Private to the protocol part.
#pragma once

#include "arm/registry/servo_model.hpp"
#include "protocol/command_parse.hpp"

namespace arm::motion::detail {

//! One Protocol 2.0 instruction packet for a raw command into `packet`.
Result encode_dxl2(const registry::ServoModel& servo, const Command& c, Bytes& packet);
//! One Protocol 1.0 instruction packet for a raw command into `packet`.
Result encode_dxl1(const registry::ServoModel& servo, const Command& c, Bytes& packet);
//! Whether Protocol 1.0 has the command (ping with an id, read, write, reg-write, action, reset,
//! sync-write, torque, bulk-read), and if not the message naming what it has.
Result in_protocol1(const Command& c);

}  // namespace arm::motion::detail
