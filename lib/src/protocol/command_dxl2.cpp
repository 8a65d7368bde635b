// Raw commands as Protocol 2.0 instruction packets (dxl2.hpp's builders), registers named from
// a registry servo's table. Facts: ROBOTIS e-manual, docs/en/dxl/protocol2.md.
#include <fmt/format.h>

#include <stdexcept>

#include "arm/protocol/dxl2.hpp"
#include "protocol/command_servo.hpp"
#include "protocol/servo_registers.hpp"

namespace arm::motion::detail {

namespace {

using registry::Register;
using registry::ServoModel;

// Protocol 2.0 ids are 0..252 (0xFD is the stuffing byte, 0xFF a header byte); 254 broadcasts.
Result check_id(int id, bool broadcast_ok) {
    if (id >= 0 && id <= dxl2::kMaxId) return std::nullopt;
    if (broadcast_ok && id == dxl2::kBroadcastId) return std::nullopt;
    return fmt::format("id {} is not a Protocol 2.0 id (expected 0..252{})", id,
                       broadcast_ok ? " or 254 = broadcast" : "");
}

Result check_ids(const std::vector<int>& ids) {
    for (int id : ids)
        if (auto e = check_id(id, false)) return e;
    return distinct_ids(ids);
}

struct ReadSpan {
    const Register* reg = nullptr;
    uint16_t length = 0;
};

Result read_span(const ServoModel& s, std::string_view reg, int length, ReadSpan& out) {
    if (reg.empty()) return "'read' needs a register";
    if (auto e = find_servo_register(s, reg, out.reg)) return e;
    return read_length(s, *out.reg, length, out.length);
}

Result encode_read_write(const ServoModel& s, const Command& c, Bytes& p) {
    if (auto e = check_id(c.id, c.kind != Kind::read)) return e;
    if (c.kind == Kind::read) {
        ReadSpan r;
        if (auto e = read_span(s, c.reg, c.length, r)) return e;
        p = dxl2::read(uint8_t(c.id), r.reg->address, r.length);
        return std::nullopt;
    }
    const Register* reg = nullptr;
    Bytes data;
    if (auto e = find_servo_register(s, c.reg, reg)) return e;
    if (auto e = write_bytes(s, *reg, c.value, data)) return e;
    p = c.kind == Kind::write ? dxl2::write(uint8_t(c.id), reg->address, data)
                              : dxl2::reg_write(uint8_t(c.id), reg->address, data);
    return std::nullopt;
}

Result encode_torque(const ServoModel& s, const Command& c, Bytes& p) {
    if (auto e = check_id(c.id, true)) return e;
    const Register* reg = s.find("torque_enable");
    if (!reg) return fmt::format("the {} has no torque_enable register", s.name);
    const Bytes data = dxl2::value_bytes(c.on ? 1 : 0, reg->size);
    p = dxl2::write(uint8_t(c.id), reg->address, data);
    return std::nullopt;
}

Result encode_sync_read(const ServoModel& s, const Command& c, Bytes& p) {
    if (auto e = check_ids(c.ids)) return e;
    ReadSpan r;
    if (auto e = read_span(s, c.reg, 0, r)) return e;
    std::vector<uint8_t> ids(c.ids.begin(), c.ids.end());
    p = dxl2::sync_read(r.reg->address, r.length, ids, c.kind == Kind::fast_sync_read);
    return std::nullopt;
}

Result encode_sync_write(const ServoModel& s, const Command& c, Bytes& p) {
    std::vector<int> ids;
    for (auto [id, v] : c.sync) ids.push_back(id);
    if (auto e = check_ids(ids)) return e;
    const Register* reg = nullptr;
    if (auto e = find_servo_register(s, c.reg, reg)) return e;
    std::vector<dxl2::SyncWriteEntry> entries;
    for (auto [id, v] : c.sync) {
        Bytes data;
        if (auto e = write_bytes(s, *reg, v, data)) return fmt::format("id {}: {}", id, *e);
        entries.push_back({uint8_t(id), std::move(data)});
    }
    p = dxl2::sync_write(reg->address, reg->size, entries);
    return std::nullopt;
}

Result bulk_ids(const Command& c) {
    std::vector<int> ids;
    for (const auto& b : c.bulk) ids.push_back(b.id);
    return check_ids(ids);
}

Result encode_bulk_read(const ServoModel& s, const Command& c, Bytes& p) {
    if (auto e = bulk_ids(c)) return e;
    std::vector<dxl2::BulkReadEntry> entries;
    for (const auto& b : c.bulk) {
        ReadSpan r;
        if (auto e = read_span(s, b.reg, b.length, r)) return fmt::format("id {}: {}", b.id, *e);
        entries.push_back({uint8_t(b.id), r.reg->address, r.length});
    }
    p = dxl2::bulk_read(entries, c.kind == Kind::fast_bulk_read);
    return std::nullopt;
}

Result encode_bulk_write(const ServoModel& s, const Command& c, Bytes& p) {
    if (auto e = bulk_ids(c)) return e;
    std::vector<dxl2::BulkWriteEntry> entries;
    for (const auto& b : c.bulk) {
        const Register* reg = nullptr;
        Bytes data;
        if (auto e = find_servo_register(s, b.reg, reg)) return fmt::format("id {}: {}", b.id, *e);
        if (auto e = write_bytes(s, *reg, b.value, data)) return fmt::format("id {}: {}", b.id, *e);
        entries.push_back({uint8_t(b.id), reg->address, std::move(data)});
    }
    p = dxl2::bulk_write(entries);
    return std::nullopt;
}

dxl2::FactoryResetOption reset_option(ResetScope scope) {
    switch (scope) {
        case ResetScope::all: return dxl2::FactoryResetOption::all;
        case ResetScope::except_id: return dxl2::FactoryResetOption::except_id;
        case ResetScope::except_id_and_baud: return dxl2::FactoryResetOption::except_id_and_baud;
    }
    return dxl2::FactoryResetOption::all;
}

Result encode_factory_reset(const Command& c, Bytes& p) {
    if (auto e = check_id(c.id, true)) return e;
    // `reset ID` (Protocol 1.0's RESET word) resets everything, as 1.0's RESET does.
    const ResetScope scope = c.kind == Kind::reset ? ResetScope::all : c.scope;
    // e-manual, Factory Reset: a broadcast reset of everything is not carried out; sending one
    // would look like it worked.
    if (c.id == dxl2::kBroadcastId && scope == ResetScope::all)
        return "servos ignore a broadcast factory reset of everything (e-manual, Factory Reset); "
               "name one id, or keep the id (except-id)";
    p = dxl2::factory_reset(uint8_t(c.id), reset_option(scope));
    return std::nullopt;
}

Result encode_upkeep(const Command& c, Bytes& p) {
    if (auto e = check_id(c.id, c.kind != Kind::backup)) return e;
    const uint8_t id = uint8_t(c.id);
    switch (c.kind) {
        case Kind::ping: p = dxl2::ping(id); break;
        case Kind::action: p = dxl2::action(id); break;
        case Kind::reboot: p = dxl2::reboot(id); break;
        case Kind::clear: p = dxl2::clear_multi_turn(id); break;
        default:
            p = dxl2::control_table_backup(id, c.backup == BackupOp::store ? dxl2::BackupOperation::store
                                                                           : dxl2::BackupOperation::restore);
            break;
    }
    return std::nullopt;
}

Result encode_one(const ServoModel& s, const Command& c, Bytes& p) {
    switch (c.kind) {
        case Kind::read:
        case Kind::write:
        case Kind::reg_write: return encode_read_write(s, c, p);
        case Kind::torque: return encode_torque(s, c, p);
        case Kind::sync_read:
        case Kind::fast_sync_read: return encode_sync_read(s, c, p);
        case Kind::sync_write: return encode_sync_write(s, c, p);
        case Kind::bulk_read:
        case Kind::fast_bulk_read: return encode_bulk_read(s, c, p);
        case Kind::bulk_write: return encode_bulk_write(s, c, p);
        case Kind::reset:
        case Kind::factory_reset: return encode_factory_reset(c, p);
        case Kind::ping:
        case Kind::action:
        case Kind::reboot:
        case Kind::clear:
        case Kind::backup: return encode_upkeep(c, p);
        default: return fmt::format("'{}' needs an arm (--model); raw commands only without one", to_string(c.kind));
    }
}

}  // namespace

Result encode_dxl2(const ServoModel& servo, const Command& c, Bytes& packet) {
    if (servo.protocol != 2)
        return fmt::format("the {} speaks Protocol {}, not 2.0 (--protocol dxl{})", servo.name,
                           servo.protocol, servo.protocol);
    try {
        return encode_one(servo, c, packet);
    } catch (const std::invalid_argument&) {
        // The builders refuse a packet above 1024 bytes (DynamixelSDK's TXPACKET_MAX_LEN).
        return fmt::format("'{}' would make a packet longer than {} bytes; split it into several "
                           "records",
                           to_string(c.kind), dxl2::kMaxPacketSize);
    }
}

}  // namespace arm::motion::detail
