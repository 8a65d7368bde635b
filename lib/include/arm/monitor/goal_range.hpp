// The goal_position values that hold a servo where it is in the mode it is in now: what --teach
// writes at the end (torque.hpp) must be one of them, or the servo refuses the goal and its
// torque stays off. Every register by name from the servo's registry model; the values are read
// from the servo itself (its limits are EEPROM settings a user may have changed).
//
// Facts (ROBOTIS e-manual, and data/servos/*.toml which transcribes them):
// - Protocol 2.0 with an operating_mode register (X series, MX 2.0): only the modes whose goal
//   register is goal_position hold a position; in the others (current, velocity, PWM) a
//   goal_position means nothing and switching the torque on drives the shaft by the mode's own
//   goal. Position mode bounds the goal by min/max_position_limit (the model's
//   operating_modes[].position_limits and goal_position's limit_min/limit_max); the extended
//   modes by goal_position's own range.
// - Protocol 1.0 (cw_angle_limit, ccw_angle_limit): both 0 is wheel mode, where the goal is not
//   used (_includes/en/dxl/control_table_angle_limit.md: "Wheel Mode | both are 0"; CW Angle
//   Limit the minimum value of Goal Position, CCW the maximum); on an MX both at the model's
//   multi_turn.angle_limits is multi-turn mode, goal_position in multi_turn.goal_min..goal_max;
//   otherwise joint mode, the goal between the two limits (else the Angle Limit error).
#pragma once

#include <cstdint>
#include <string>

#include "arm/transport/servo_setup.hpp"

namespace arm::monitor {

struct GoalRange {
    setup::Outcome outcome;  //!< refused: no position mode (the message says which and what to do)
    int64_t lo = 0, hi = 0;  //!< goal_position's bounds, inclusive [raw units]
    std::string bounds;      //!< what bounds it: "min_position_limit ~ max_position_limit", ...
};

//! The range of goal_position that `session`'s servo takes now, its registers read from it.
GoalRange goal_range(setup::Session& session);

}  // namespace arm::monitor
