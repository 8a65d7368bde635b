// What arm-record --teach does to the arm's servos: their torque off, so that a hand can move
// them, and at the end back on where the hand left them. Switching the torque on makes a
// Protocol 1.0 servo drive to its goal_position, which still holds the last commanded goal (the
// X series takes its present position as the goal itself, as the simulated 2.0 servo does): so
// each servo's present_position is written into goal_position first and the arm holds where it
// is, whatever the model (a 1.0 servo's write of goal_position switches its torque on by itself;
// the torque_enable write then confirms it). Registers by name from each servo's registry model, every write checked
// and read back by setup::Session.
//
// A hand can take a joint past the servo's position limits (min/max_position_limit, the angle
// limits), where the servo refuses that goal: the goal is clamped into the limits the servo has
// now (goal_range.hpp), and the clamp reported. A servo whose mode gives goal_position no meaning
// (velocity, current, PWM, wheel mode) cannot be held there: check_holdable refuses it before
// anything is switched off.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "arm/transport/port.hpp"
#include "arm/transport/servo_setup.hpp"

namespace arm::monitor {

//! Whether every servo is in a mode where goal_position holds it (goal_range.hpp), each asked;
//! the first failure (refused: which servo, its mode and what to set), else ok.
setup::Outcome check_holdable(Transport& transport, const std::vector<setup::Servo>& servos,
                              const setup::LinkOptions& link);

//! torque_enable 0 on every servo, each tried even when one before it failed; the first failure
//! (its message naming the id), else ok.
setup::Outcome torque_off(Transport& transport, const std::vector<setup::Servo>& servos, const setup::LinkOptions& link);

//! A goal moved into the servo's limits: present_position `from`, goal_position `to` [raw units].
struct Clamp {
    int id = 0;
    int64_t from = 0, to = 0;
    int64_t lo = 0, hi = 0;  //!< the goal range it was clamped into [raw units]
    std::string bounds;      //!< what bounds it (GoalRange::bounds)
};

struct Held {
    setup::Outcome outcome;      //!< the first failure, else ok
    std::vector<Clamp> clamped;  //!< every servo whose goal was clamped, in order
};

//! goal_position := present_position clamped into the servo's goal range, then torque_enable 1,
//! on every servo, each tried even when one before it failed.
Held hold_where_they_are(Transport& transport, const std::vector<setup::Servo>& servos, const setup::LinkOptions& link);

//! --teach's start: check_holdable (nothing is switched off when a servo cannot be held), then
//! torque_off; when that fails part-way, every servo is held again (hold_where_they_are, into
//! `restored`), so that a failed start leaves no servo limp. The first failure ("torque off: "
//! before torque_off's message), else ok.
setup::Outcome start_teaching(Transport& transport, const std::vector<setup::Servo>& servos,
                              const setup::LinkOptions& link, Held& restored);

}  // namespace arm::monitor
