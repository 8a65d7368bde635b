#include "protocol/servo_registers.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "protocol/command_parse.hpp"

namespace arm::motion::detail {

std::optional<std::string> find_servo_register(const registry::ServoModel& servo,
                                               std::string_view text, const registry::Register*& out) {
    long address = 0;
    out = parse_long(text, address) ? (address >= 0 && address <= 0xFFFF ? servo.at(uint16_t(address)) : nullptr)
                                    : servo.find(text);
    if (out) return std::nullopt;
    return fmt::format("'{}' is not a {} register (a control-table name such as goal_position, or "
                       "the address where one starts)",
                       text, servo.name);
}

std::optional<std::string> read_length(const registry::ServoModel& servo, const registry::Register& reg,
                                       int length, uint16_t& out) {
    const int len = length ? length : reg.size;
    if (reg.address + len > servo.table_size())
        return fmt::format("read of {} bytes from {} (address {}) runs past the end of the {} "
                           "table ({} bytes)",
                           len, reg.name, reg.address, servo.name, servo.table_size());
    out = uint16_t(len);
    return std::nullopt;
}

std::optional<std::string> write_bytes(const registry::ServoModel& servo, const registry::Register& reg,
                                       long value, std::vector<uint8_t>& out) {
    if (!reg.writable())
        return fmt::format("{} (address {}) is read-only on the {}", reg.name, reg.address, servo.name);
    auto bytes = registry::encode_value(reg, value);
    if (!bytes)
        return fmt::format("{} = {} is outside its range {}..{} on the {}", reg.name, value, reg.min,
                           reg.max, servo.name);
    out = std::move(*bytes);
    return std::nullopt;
}

std::optional<std::string> distinct_ids(const std::vector<int>& ids) {
    for (size_t i = 0; i < ids.size(); ++i)
        if (std::find(ids.begin() + long(i) + 1, ids.end(), ids[i]) != ids.end())
            return fmt::format("id {} is named twice (each servo once a packet)", ids[i]);
    return std::nullopt;
}

}  // namespace arm::motion::detail
