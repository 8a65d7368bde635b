// Registers of a registry servo as raw commands name them (command_servo.cpp): by name or by
// the address where one starts, checked reads and writes. Private to the protocol part.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arm/registry/servo_model.hpp"

namespace arm::motion::detail {

//! The register `text` names (its name, or a decimal / 0x address where one starts) in `servo`'s
//! table, or the message saying it is none.
std::optional<std::string> find_servo_register(const registry::ServoModel& servo,
                                               std::string_view text, const registry::Register*& out);

//! The bytes a READ of `length` bytes (0 = the register's size) at `reg` asks for, checked to
//! end inside the table.
std::optional<std::string> read_length(const registry::ServoModel& servo, const registry::Register& reg,
                                       int length, uint16_t& out);

//! The little-endian bytes a write of `value` to `reg` sends; refuses a read-only register or a
//! value outside its range.
std::optional<std::string> write_bytes(const registry::ServoModel& servo, const registry::Register& reg,
                                       long value, std::vector<uint8_t>& out);

//! Each id once: a second reply (or a second write) from one servo is no command anyone means.
std::optional<std::string> distinct_ids(const std::vector<int>& ids);

}  // namespace arm::motion::detail
