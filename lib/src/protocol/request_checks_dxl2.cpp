// The Protocol 2.0 request checks (request_checks_dxl2.hpp): a packet's writes, servo by servo,
// against the registry model's control table. Instruction layouts from the ROBOTIS e-manual,
// docs/en/dxl/protocol2.md (ROBOTIS-GIT/emanual): WRITE and REG_WRITE carry ADDR(2) DATA;
// SYNC_WRITE ADDR(2) LEN(2) then ID DATA(LEN) per servo; BULK_WRITE per servo ID ADDR(2) LEN(2)
// DATA(LEN).
#include "arm/protocol/request_checks_dxl2.hpp"

#include <fmt/format.h>

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "arm/protocol/dxl2.hpp"

namespace arm::dxl2check {
namespace {

using dxl2::Instruction;
using registry::Register;
using registry::ServoModel;

// The registers whose write would take the servo off the bus arm-send talks to: a new id, a new
// line rate, the other protocol.
constexpr std::array<std::string_view, 3> kAddressing = {"id", "baud_rate", "protocol_type"};

struct Write {
    int id = 0;
    unsigned address = 0;
    std::span<const std::uint8_t> data;
};

unsigned u16(std::span<const std::uint8_t> p, size_t at) { return static_cast<unsigned>(p[at] | (p[at + 1] << 8)); }

// The writes of a packet, or why its parameters hold none that can be checked.
struct Writes {
    std::vector<Write> list;
    std::string malformed;
};

Writes writes_of(Instruction code, int id, std::span<const std::uint8_t> p) {
    Writes w;
    switch (code) {
        case Instruction::write:
        case Instruction::reg_write:
            if (p.size() < 3) w.malformed = "no data after the address";
            else w.list.push_back({id, u16(p, 0), p.subspan(2)});
            break;
        case Instruction::sync_write: {
            const size_t n = p.size() >= 4 ? u16(p, 2) : 0;
            if (n == 0 || (p.size() - 4) % (1 + n) != 0) {
                w.malformed = "its entries are not ID and DATA of the length it gives";
                break;
            }
            for (size_t at = 4; at < p.size(); at += 1 + n) w.list.push_back({p[at], u16(p, 0), p.subspan(at + 1, n)});
            break;
        }
        case Instruction::bulk_write: {
            size_t at = 0;
            while (at + 5 <= p.size() && u16(p, at + 3) > 0 && at + 5 + u16(p, at + 3) <= p.size()) {
                w.list.push_back({p[at], u16(p, at + 1), p.subspan(at + 5, u16(p, at + 3))});
                at += 5 + u16(p, at + 3);
            }
            if (at != p.size() || w.list.empty()) w.malformed = "its entries are not ID ADDR LEN DATA";
            break;
        }
        default: break;
    }
    return w;
}

// The bound a limit register gives, at its registry default; nullopt without one.
std::optional<int64_t> limit_default(const ServoModel& m, const std::string& name) {
    if (name.empty()) return std::nullopt;
    const Register* r = m.find(name);
    return r ? r->default_value : std::nullopt;
}

std::string check_value(const ServoModel& m, const Register& r, int64_t v, int id) {
    if (v < r.min || v > r.max)
        return fmt::format("id {}: {} {} is outside its range {}..{} ({})", id, r.name, v, r.min, r.max, m.name);
    auto lo = limit_default(m, r.limit_min), hi = limit_default(m, r.limit_max);
    std::string names = fmt::format("{}..{}", r.limit_min, r.limit_max);
    if (const auto both = limit_default(m, r.limit)) {
        lo = -*both;
        hi = *both;
        names = fmt::format("-{0}..{0}", r.limit);
    }
    if ((lo && v < *lo) || (hi && v > *hi))
        return fmt::format("id {}: {} {} is outside {}..{} ({}, their {} defaults)", id, r.name, v,
                           lo.value_or(r.min), hi.value_or(r.max), names, m.name);
    return "";
}

std::string check_register(const ServoModel& m, const Register& r, std::span<const std::uint8_t> bytes, int id) {
    for (std::string_view a : kAddressing)
        if (r.name == a) return fmt::format("id {}: a write of {} takes the servo off this bus", id, r.name);
    if (!r.writable()) return fmt::format("id {}: {} (address {}) is read-only", id, r.name, r.address);
    if (r.area == registry::Area::eeprom)
        return fmt::format("id {}: {} (address {}) is in the EEPROM area (set it up with arm-servo)", id, r.name,
                           r.address);
    const std::optional<int64_t> v = registry::decode_value(r, bytes);
    return v ? check_value(m, r, *v, id) : fmt::format("id {}: {} holds no number", id, r.name);
}

std::string check_write(const ServoModel& m, const Write& w) {
    const unsigned end = w.address + static_cast<unsigned>(w.data.size());
    for (unsigned at = w.address; at < end;) {
        const Register* r = at <= 0xFFFF ? m.covering(static_cast<std::uint16_t>(at)) : nullptr;
        if (!r) return fmt::format("id {}: address {} is no register of the {}", w.id, at, m.name);
        if (r->address < at || r->address + r->size > end)
            return fmt::format("id {}: a write of part of {} (address {}, {} bytes)", w.id, r->name, r->address,
                               r->size);
        if (std::string e = check_register(m, *r, w.data.subspan(at - w.address, r->size), w.id); !e.empty()) return e;
        at += r->size;
    }
    return "";
}

// A broadcast write: checked on the model of every servo the map names (the message naming that
// servo), and on the fallback's for the others (naming the broadcast id).
std::string check_broadcast(const ServoMap& servos, const Write& w) {
    if (servos.by_id.empty() && !servos.fallback) return "a broadcast write, and no servo model given (--servo or --servos)";
    for (const auto& [id, m] : servos.by_id)
        if (std::string e = check_write(*m, {id, w.address, w.data}); !e.empty()) return e;
    return servos.fallback ? check_write(*servos.fallback, w) : "";
}

}  // namespace

const ServoModel* ServoMap::model_of(int id) const {
    if (auto it = by_id.find(id); it != by_id.end()) return it->second;
    return fallback;
}

std::string refusal(std::span<const std::uint8_t> packet, const ServoMap& servos) {
    const dxl2::ParseResult r = dxl2::parse_packet(packet);
    if (r.status != dxl2::ParseStatus::ok || r.frame.is_status()) return "not a Protocol 2.0 instruction packet";
    const std::optional<Instruction> code = dxl2::instruction_from_byte(r.frame.instruction);
    if (!code) return fmt::format("instruction 0x{:02X} is no Protocol 2.0 instruction", r.frame.instruction);
    if (*code == Instruction::factory_reset)
        return fmt::format("id {}: FACTORY_RESET takes the servo off this bus (id and rate reset)", r.frame.id);
    const Writes writes = writes_of(*code, r.frame.id, r.frame.params);
    if (!writes.malformed.empty()) return fmt::format("{}: {}", dxl2::to_string(*code), writes.malformed);
    for (const Write& w : writes.list) {
        if (w.id == dxl2::kBroadcastId) {
            if (std::string e = check_broadcast(servos, w); !e.empty()) return e;
            continue;
        }
        const ServoModel* m = servos.model_of(w.id);
        if (!m) return fmt::format("id {}: no servo model for this id (--servo or --servos names it)", w.id);
        if (std::string e = check_write(*m, w); !e.empty()) return e;
    }
    return "";
}

void collect_addressed_ids(std::span<const std::uint8_t> packet, const ServoMap& servos, std::set<int>& ids) {
    const dxl2::ParseResult r = dxl2::parse_packet(packet);
    if (r.status != dxl2::ParseStatus::ok || r.frame.is_status()) return;
    const std::optional<Instruction> code = dxl2::instruction_from_byte(r.frame.instruction);
    const std::span<const std::uint8_t> p = r.frame.params;
    if (!code) return;
    switch (*code) {
        case Instruction::sync_read:
        case Instruction::fast_sync_read:
            for (size_t at = 4; at < p.size(); ++at) ids.insert(p[at]);
            return;
        case Instruction::bulk_read:
        case Instruction::fast_bulk_read:
            for (size_t at = 0; at + 5 <= p.size(); at += 5) ids.insert(p[at]);
            return;
        case Instruction::sync_write:
        case Instruction::bulk_write:
            for (const Write& w : writes_of(*code, r.frame.id, p).list) ids.insert(w.id);
            return;
        default: break;
    }
    if (r.frame.id != dxl2::kBroadcastId) {
        ids.insert(r.frame.id);
        return;
    }
    for (const auto& [id, m] : servos.by_id) ids.insert(id);
}

}  // namespace arm::dxl2check
