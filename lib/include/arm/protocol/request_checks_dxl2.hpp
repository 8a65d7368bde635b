// What arm-send refuses to send to Protocol 2.0 servos without --unsafe: every packet is decoded
// and each write it makes (WRITE, REG_WRITE, SYNC_WRITE and BULK_WRITE entries, a broadcast
// write on every servo known) is checked against the control table of the servo's registry
// model (data/servos/). Refused:
// - a write of a byte that is no register, of a read-only register, or of part of a register
//   (the servo would combine the bytes with ones of any value);
// - a value outside the register's range, or outside the bounds its limit registers give
//   (goal_position within min/max_position_limit, goal_velocity within velocity_limit, ...),
//   taken at their registry defaults: the widest the servo is shipped with, never wider;
// - a write of the id, baud_rate or protocol_type (the servo would leave the bus) or of any
//   other EEPROM-area register (operating mode, limits: arm-servo sets those up, checked);
// - FACTORY_RESET (the servo would come back at id 1 and its initial rate);
// - a write to an id whose model is unknown, and a packet that is no 2.0 instruction.
// Reads, PING, ACTION (its REG_WRITE was checked), REBOOT, CLEAR and the backup pass.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <string>

#include "arm/registry/servo_model.hpp"

namespace arm::dxl2check {

//! Which registry model each servo id is: named per id (--servos), else `fallback` (--servo).
struct ServoMap {
    const registry::ServoModel* fallback = nullptr;
    std::map<int, const registry::ServoModel*> by_id;
    //! The model of servo `id`, or nullptr when neither names one.
    const registry::ServoModel* model_of(int id) const;
};

//! "" when `packet` may be sent, else why not, naming the servo id and the register.
std::string refusal(std::span<const std::uint8_t> packet, const ServoMap& servos);

//! Adds the servo ids a 2.0 instruction addresses to `ids`: its id, or the entries of a SYNC or
//! BULK instruction; a broadcast of another instruction adds every id of `servos`. Nothing for a
//! packet that is no 2.0 instruction.
void collect_addressed_ids(std::span<const std::uint8_t> packet, const ServoMap& servos, std::set<int>& ids);

}  // namespace arm::dxl2check
