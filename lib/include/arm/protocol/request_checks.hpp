// What a tool that sends request packets checks before and after sending one: whether its
// targets stay inside the model's limits, and which devices it addresses.
#pragma once

#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <utility>

#include "arm/model/model.hpp"
#include "arm/protocol/command.hpp"

namespace arm::motion {

//! "" when every target of a packet is inside the model's joint and gripper limits, else why not
//! ("joint 2 (shoulder) goal 95.000 deg is outside its limits -90.0..90.0 deg"). Half a device
//! unit of slack: a goal the encoder rounded to the limit's raw value is inside.
std::string limit_violation(const Model& model, const Targets& targets);

//! Whether a goal `angle` [rad] is inside `min`..`max` [rad] with that half unit of slack.
bool goal_inside(const Actuator& actuator, double min, double max, double angle);
//! The raw goal positions of `device` that goal_inside accepts, lowest and highest, within the
//! device's raw range.
std::pair<int, int> raw_goal_range(const Actuator& actuator, const BusDevice& device, double min, double max);

//! Adds the device ids a request addresses to `ids`: a SYNC_WRITE's entries, an arm packet's
//! JIDs, the addressed id, or every device of the model for a broadcast. Nothing for a packet
//! that is not a valid request of the model's protocol.
void collect_addressed_ids(const Model& model, std::span<const uint8_t> request, std::set<int>& ids);

}  // namespace arm::motion
