// The raw-command encoders that name registers from a registry servo (no arm): Protocol 2.0
// (command_dxl2.cpp) and Protocol 1.0 (command_servo.cpp). Private to the protocol part.
#pragma once

#include <functional>
#include <span>

#include "arm/model/model.hpp"
#include "arm/registry/servo_model.hpp"
#include "protocol/command_parse.hpp"

namespace arm::motion::detail {

//! One Protocol 2.0 instruction packet for a raw command into `packet`.
Result encode_dxl2(const registry::ServoModel& servo, const Command& c, Bytes& packet);
//! One Protocol 1.0 instruction packet for a raw command into `packet`.
Result encode_dxl1(const registry::ServoModel& servo, const Command& c, Bytes& packet);
//! Motion records and raw commands for a Protocol 2.0 arm model (command_arm2.cpp): each id's
//! registers from its joint's registry servo.
Result encode_dxl2_arm(const Model& model, const Command& c, Bytes& out, std::vector<size_t>* ends);

//! A Protocol 2.0 write's effect on one servo's motion registers: the whole-register values of
//! goal_position, profile_velocity and torque_enable it writes, each unset when not written whole.
struct Dxl2MotionFields {
    std::optional<int64_t> goal, profile_velocity, torque;
};
Dxl2MotionFields dxl2_motion_fields(const registry::ServoModel& servo, uint16_t address,
                                    std::span<const uint8_t> data);
//! Walks the writes of a 2.0 instruction packet (WRITE, REG_WRITE, SYNC_WRITE and BULK_WRITE
//! entries) as (id, address, data); returns why the packet is no valid 2.0 instruction, or "".
std::string for_each_dxl2_write(std::span<const uint8_t> packet,
                                const std::function<void(int, uint16_t, std::span<const uint8_t>)>& write);
//! A joint speed [rad/s] from a profile_velocity value of `servo` (0: no profile, the joint's
//! `max_speed`).
double dxl2_profile_speed(const registry::ServoModel& servo, int64_t value, double max_speed);

// What the encoders of a model's motion share (command.cpp).
std::string what_name(int index);  //!< "joint 3", or "gripper" for kGripperIndex
std::optional<std::string> check_joint(const Joint& j, int index, double q);
std::optional<std::string> check_gripper(const Gripper& g, double a);
//! Raw position of one device for q [rad], rounded, within the actuator's raw range.
std::optional<std::string> raw_position(const Actuator& act, const BusDevice& dev, double q, int what, int& raw);

//! Whether Protocol 1.0 has the command (ping with an id, read, write, reg-write, action, reset,
//! sync-write, torque, bulk-read), and if not the message naming what it has.
Result in_protocol1(const Command& c);

}  // namespace arm::motion::detail
