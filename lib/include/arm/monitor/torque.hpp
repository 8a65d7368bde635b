// What arm-record --teach does to the arm's servos: their torque off, so that a hand can move
// them, and at the end back on where the hand left them. Switching the torque on makes a
// Protocol 1.0 servo drive to its goal_position, which still holds the last commanded goal (the
// X series takes its present position as the goal itself, as the simulated 2.0 servo does): so
// each servo's present_position is written into goal_position first and the arm holds where it
// is, whatever the model (a 1.0 servo's write of goal_position switches its torque on by itself;
// the torque_enable write then confirms it). Registers by name from each servo's registry model, every write checked
// and read back by setup::Session.
#pragma once

#include <vector>

#include "arm/transport/port.hpp"
#include "arm/transport/servo_setup.hpp"

namespace arm::monitor {

//! torque_enable 0 on every servo, each tried even when one before it failed; the first failure
//! (its message naming the id), else ok.
setup::Outcome torque_off(Transport& transport, const std::vector<setup::Servo>& servos, const setup::LinkOptions& link);

//! goal_position := present_position, then torque_enable 1, on every servo, each tried even when
//! one before it failed; the first failure, else ok.
setup::Outcome hold_where_they_are(Transport& transport, const std::vector<setup::Servo>& servos,
                                   const setup::LinkOptions& link);

}  // namespace arm::monitor
