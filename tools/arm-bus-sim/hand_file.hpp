// arm-bus-sim --hand FILE: the points of a hand moving limp servos, one `t_s id deg` line each
// (arm/sim/hand.hpp says what the simulator does with them).
#pragma once

#include <string>
#include <vector>

#include "arm/sim/hand.hpp"

namespace armsim {

//! The points of `path`; false and `error` ("line N: what") on a line that is not three numbers
//! in their ranges, or why the file cannot be read.
bool read_hand_file(const std::string& path, std::vector<arm::sim::HandMove>& moves, std::string& error);

}  // namespace armsim
