// The timed joint record every tool that writes joint histories prints (arm-record's samples,
// arm-bus-sim's --trace): 'q1 .. qn t=MS', or with --json {"t_ms":T,"q":[...]}; what arm-traj
// and arm-packet-encode read back.
#pragma once

#include <fmt/format.h>

#include <optional>
#include <vector>

#include "arm/base/time.hpp"
#include "arm/model/model.hpp"
#include "cli.hpp"

namespace armcli {

//! Appends one sample: `q` [rad, or mm for a prismatic joint] printed in degrees (radians with
//! format.rad) for a model's revolute joints, mm for its prismatic ones; without a model (registry
//! servos, one value each) every value as an angle. `t` [ns] is printed in ms with three decimals
//! (microsecond resolution, finer than any sample period the tools allow).
void append_joint_sample(fmt::memory_buffer& b, const FormatOptions& format, const std::optional<arm::Model>& model,
                         const std::vector<double>& q, arm::Nanos t);

}  // namespace armcli
