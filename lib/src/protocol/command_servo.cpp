// Raw commands as Protocol 1.0 instruction packets for any registry servo (AX, RX, MX 1.0):
// registers named from its table (data/servos/*.toml), values checked against it.
#include <fmt/format.h>

#include <stdexcept>

#include "protocol/command_servo.hpp"
#include "protocol/servo_registers.hpp"

namespace arm::motion::detail {

namespace {

using registry::Register;
using registry::ServoModel;

Result check_id(int id, bool broadcast_ok) {
    if (id >= 0 && id <= dxl::kMaxId) return std::nullopt;
    if (broadcast_ok && id == dxl::kBroadcastId) return std::nullopt;
    return fmt::format("id {} is not a Protocol 1.0 id (expected 0..253{})", id,
                       broadcast_ok ? " or 254 = broadcast" : "");
}

Result register_of(const ServoModel& s, std::string_view text, const Register*& reg) {
    if (text.empty()) return "the command needs a register";
    return find_servo_register(s, text, reg);
}

Result encode_read_write(const ServoModel& s, const Command& c, Bytes& p) {
    if (auto e = check_id(c.id, c.kind != Kind::read)) return e;
    const Register* reg = nullptr;
    if (auto e = register_of(s, c.reg, reg)) return e;
    if (c.kind == Kind::read) {
        uint16_t len = 0;
        if (auto e = read_length(s, *reg, c.length, len)) return e;
        p = dxl::read(uint8_t(c.id), uint8_t(reg->address), uint8_t(len));
        return std::nullopt;
    }
    Bytes data;
    if (auto e = write_bytes(s, *reg, c.value, data)) return e;
    p = c.kind == Kind::write ? dxl::write(uint8_t(c.id), uint8_t(reg->address), data)
                              : dxl::reg_write(uint8_t(c.id), uint8_t(reg->address), data);
    return std::nullopt;
}

Result encode_torque(const ServoModel& s, const Command& c, Bytes& p) {
    if (auto e = check_id(c.id, true)) return e;
    const Register* reg = s.find("torque_enable");
    if (!reg) return fmt::format("the {} has no torque_enable register", s.name);
    const uint8_t v[] = {uint8_t(c.on ? 1 : 0)};
    p = dxl::write(uint8_t(c.id), uint8_t(reg->address), v);
    return std::nullopt;
}

Result encode_sync_write(const ServoModel& s, const Command& c, Bytes& p) {
    const Register* reg = nullptr;
    if (auto e = register_of(s, c.reg, reg)) return e;
    std::vector<dxl::SyncWriteEntry> entries;
    std::vector<int> ids;
    for (auto [id, v] : c.sync) {
        Bytes data;
        if (auto e = check_id(id, false)) return e;
        if (auto e = write_bytes(s, *reg, v, data)) return fmt::format("id {}: {}", id, *e);
        entries.push_back({uint8_t(id), std::move(data)});
        ids.push_back(id);
    }
    if (auto e = distinct_ids(ids)) return e;
    p = dxl::sync_write(uint8_t(reg->address), reg->size, entries);
    return std::nullopt;
}

// BULK_READ of Protocol 1.0 (e-manual, docs/en/dxl/protocol1.md, Bulk Read): 00 {LEN ID ADDR}...,
// for a model whose registry file says it answers it (the MX series; bulk_read = true).
Result encode_bulk_read(const ServoModel& s, const Command& c, Bytes& p) {
    if (!s.bulk_read)
        return fmt::format("the {} does not answer Protocol 1.0's BULK_READ (data/servos/{}.toml has no bulk_read; "
                           "the MX series does): read each servo with 'read'", s.name, s.name);
    std::vector<dxl::BulkReadEntry> entries;
    std::vector<int> ids;
    for (const auto& b : c.bulk) {
        const Register* reg = nullptr;
        uint16_t len = 0;
        if (auto e = check_id(b.id, false)) return e;
        if (auto e = register_of(s, b.reg, reg)) return fmt::format("id {}: {}", b.id, *e);
        if (auto e = read_length(s, *reg, b.length, len)) return fmt::format("id {}: {}", b.id, *e);
        if (len > 0xFF) return fmt::format("id {}: a Protocol 1.0 read takes at most 255 bytes", b.id);
        entries.push_back({uint8_t(len), uint8_t(b.id), uint8_t(reg->address)});
        ids.push_back(b.id);
    }
    if (auto e = distinct_ids(ids)) return e;
    p = dxl::bulk_read(entries);
    return std::nullopt;
}

Result encode_one(const ServoModel& s, const Command& c, Bytes& p) {
    switch (c.kind) {
        case Kind::ping:
            if (auto e = check_id(c.id, false)) return e;
            p = dxl::ping(uint8_t(c.id));
            return std::nullopt;
        case Kind::action: p = dxl::action(); return std::nullopt;
        case Kind::reset:
        case Kind::factory_reset:
            if (auto e = check_id(c.id, true)) return e;
            p = dxl::reset(uint8_t(c.id));
            return std::nullopt;
        case Kind::read:
        case Kind::write:
        case Kind::reg_write: return encode_read_write(s, c, p);
        case Kind::torque: return encode_torque(s, c, p);
        case Kind::sync_write: return encode_sync_write(s, c, p);
        case Kind::bulk_read: return encode_bulk_read(s, c, p);
        default: return fmt::format("'{}' needs an arm (--model); raw commands only without one", to_string(c.kind));
    }
}

}  // namespace

Result in_protocol1(const Command& c) {
    if (c.kind == Kind::ping && c.all)
        return "Protocol 1.0 servos do not answer a broadcast PING (one would be a collision of "
               "replies); ping each id, or let arm-scan sweep them";
    if (c.kind == Kind::factory_reset && c.scope != ResetScope::all)
        return "Protocol 1.0's RESET resets everything, the id and baud rate too; keeping them "
               "(except-id, except-id-and-baud) is Protocol 2.0";
    switch (c.kind) {
        case Kind::sync_read:
        case Kind::fast_sync_read:
        case Kind::fast_bulk_read:
        case Kind::bulk_write:
        case Kind::reboot:
        case Kind::clear:
        case Kind::backup:
            return fmt::format("'{}' is a Protocol 2.0 instruction; Protocol 1.0 has ping, read, "
                               "write, reg-write, action, reset, sync-write, bulk-read and torque",
                               to_string(c.kind));
        default: return std::nullopt;
    }
}

Result encode_dxl1(const ServoModel& servo, const Command& c, Bytes& packet) {
    if (servo.protocol != 1)
        return fmt::format("the {} speaks Protocol {}, not 1.0 (--protocol dxl{})", servo.name,
                           servo.protocol, servo.protocol);
    if (auto e = in_protocol1(c)) return e;
    try {
        return encode_one(servo, c, packet);
    } catch (const std::invalid_argument&) {
        // dxl::sync_write refuses a packet above 250 bytes (DynamixelSDK's TXPACKET_MAX_LEN).
        return fmt::format("'{}' would make a packet longer than {} bytes; split it into several "
                           "records",
                           to_string(c.kind), dxl::kMaxPacketSize);
    }
}

}  // namespace arm::motion::detail
