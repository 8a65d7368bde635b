// A hand moving simulated servos (arm-bus-sim --hand FILE), so that teaching by hand can be
// tried without an arm: a servo whose torque is off has its present position moved along a path
// of timed points, linearly between them, and left at the last one; before the first point's
// time the hand has not taken it. While the torque is on the servo holds against the hand, as a
// real one does (up to its stall torque, which the simulator does not model), and the path does
// not move it. The shaft's velocity under the hand reads 0: only the position is the hand's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "arm/base/time.hpp"
#include "arm/sim/bus.hpp"

namespace arm::sim {

//! One point of a servo's path: its position at a time.
struct HandPoint {
    Nanos t = 0;          //!< from the bus's start [ns]
    double position = 0;  //!< present_position [raw units]
};
//! Points in time order (equal times: the later one wins from then on).
using HandPath = std::vector<HandPoint>;

//! Where the hand holds the servo at `t`: interpolated between the points around it, the last
//! point's after it; nullopt before the first point (or for an empty path).
std::optional<double> hand_position(const HandPath& path, Nanos t);

//! A point as a hand file gives it (`t_s id deg` lines): a servo id and its present_position in
//! degrees by the servo's registry unit, at a time; `line` for messages.
struct HandMove {
    Nanos t = 0;
    int id = 0;
    double deg = 0;
    long line = 0;
};

//! Gives each servo of `bus` that `moves` names its path, the degrees turned into raw units by
//! its model's present_position unit. false and `error` ("line N: ...") for an id that is no
//! simulated Dynamixel servo on the bus, a position outside the register's range, or a time
//! before the previous point of the same servo.
bool attach_hands(Bus& bus, const std::vector<HandMove>& moves, std::string& error);

}  // namespace arm::sim
