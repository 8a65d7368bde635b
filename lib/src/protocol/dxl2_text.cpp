#include "arm/protocol/dxl2_text.hpp"

#include <cstring>

#include "arm/protocol/dxl2.hpp"
#include "arm/records/hex_line.hpp"
#include "arm/registry/registry.hpp"

namespace arm::text {

namespace {

using Buf = fmt::memory_buffer;
using dxl2::Instruction;

uint16_t le16(std::span<const uint8_t> b, size_t i) { return uint16_t(b[i] | (b[i + 1] << 8)); }

void put(Buf& out, std::string_view s) { out.append(s.data(), s.data() + s.size()); }

// The parameters of a framed packet with the stuffing removed (the framer checked the CRC).
dxl2::Frame frame_of(std::span<const uint8_t> packet) { return dxl2::parse_packet(packet).frame; }

std::string_view reset_option_name(uint8_t option) {
    switch (option) {
        case uint8_t(dxl2::FactoryResetOption::all): return "all";
        case uint8_t(dxl2::FactoryResetOption::except_id): return "except_id";
        case uint8_t(dxl2::FactoryResetOption::except_id_and_baud): return "except_id_and_baud";
    }
    return "unknown";
}

// What the fixed parameters of a FACTORY_RESET, CLEAR or CONTROL_TABLE_BACKUP say.
std::string_view option_text(uint8_t instruction, std::span<const uint8_t> params) {
    if (params.empty()) return "";
    if (instruction == uint8_t(Instruction::factory_reset)) return reset_option_name(params[0]);
    if (instruction == uint8_t(Instruction::control_table_backup))
        return params[0] == uint8_t(dxl2::BackupOperation::store)     ? "store"
               : params[0] == uint8_t(dxl2::BackupOperation::restore) ? "restore"
                                                                      : "unknown";
    if (instruction == uint8_t(Instruction::clear)) return params[0] == 1 ? "multi_turn" : "unknown";
    return "";
}

}  // namespace

const registry::ServoModel* Dxl2Text::servo_for(uint8_t id) const { return servo_ ? servo_ : pinged_[id]; }

const Dxl2Text::Asked* Dxl2Text::asked_of(uint8_t id) const {
    for (size_t i = 0; i < asked_count_; ++i)
        if (asked_[i].id == id) return &asked_[i];
    return nullptr;
}

// Remembers what a request asks the servos to send back.
void Dxl2Text::remember(uint8_t instruction, uint8_t id, std::span<const uint8_t> p) {
    asked_count_ = 0;
    fast_ = false;
    ping_ = instruction == uint8_t(Instruction::ping);
    const auto ins = static_cast<Instruction>(instruction);
    if (ins == Instruction::read && p.size() == 4) {
        asked_[asked_count_++] = {id, le16(p, 0), le16(p, 2)};
    } else if ((ins == Instruction::sync_read || ins == Instruction::fast_sync_read) && p.size() >= 4) {
        for (size_t i = 4; i < p.size() && asked_count_ < asked_.size(); ++i)
            asked_[asked_count_++] = {p[i], le16(p, 0), le16(p, 2)};
        fast_ = ins == Instruction::fast_sync_read;
    } else if (ins == Instruction::bulk_read || ins == Instruction::fast_bulk_read) {
        for (size_t i = 0; i + 5 <= p.size() && asked_count_ < asked_.size(); i += 5)
            asked_[asked_count_++] = {p[i], le16(p, i + 1), le16(p, i + 3)};
        fast_ = ins == Instruction::fast_bulk_read;
    }
}

// "present_position=2048 (180.2 deg)" for each register the bytes hold, from `address` on;
// a byte no register of the servo starts at (or no servo known) as "byteA=0xHH".
void Dxl2Text::data_fields(uint8_t id, uint16_t address, std::span<const uint8_t> data, Buf& out,
                           bool first_space) const {
    auto it = fmt::appender(out);
    const registry::ServoModel* s = servo_for(id);
    if (json_) put(out, ",\"fields\":[");
    for (size_t i = 0; i < data.size();) {
        const unsigned a = address + i;
        const registry::Register* r = s && a <= 0xFFFF ? s->at(uint16_t(a)) : nullptr;
        const bool whole = r && i + r->size <= data.size();
        const auto bytes = data.subspan(i, whole ? r->size : 1);
        const auto value = whole ? registry::decode_value(*r, bytes) : std::nullopt;
        const auto physical = value ? registry::physical_value(*s, *r, *value) : std::nullopt;
        const registry::Unit* unit = r ? registry::find_unit(r->unit) : nullptr;
        if (json_) {
            if (i) out.push_back(',');
            if (value) {
                fmt::format_to(it, "{{\"address\":{},\"name\":\"{}\",\"value\":{}", a, r->name, *value);
                if (physical) fmt::format_to(it, ",\"physical\":{:.3f},\"unit\":\"{}\"", *physical, unit->symbol);
                out.push_back('}');
            } else {
                fmt::format_to(it, "{{\"address\":{},\"byte\":{}}}", a, bytes[0]);
            }
        } else if (value) {
            fmt::format_to(it, "{}{}={}", i || first_space ? " " : "", r->name, *value);
            if (physical) fmt::format_to(it, " ({:.1f} {})", *physical, unit->symbol);
        } else {
            fmt::format_to(it, "{}byte{}=0x{:02X}", i || first_space ? " " : "", a, bytes[0]);
        }
        i += bytes.size();
    }
    if (json_) out.push_back(']');
}

// A read's register: "present_position/4" (JSON: address, register, length).
void Dxl2Text::register_field(uint8_t id, uint16_t address, uint16_t length, Buf& out) const {
    auto it = fmt::appender(out);
    const registry::ServoModel* s = servo_for(id);
    const registry::Register* r = s ? s->at(address) : nullptr;
    if (json_) {
        fmt::format_to(it, "\"address\":{},\"length\":{}", address, length);
        if (r) fmt::format_to(it, ",\"register\":\"{}\"", r->name);
    } else if (r) {
        fmt::format_to(it, "{}/{}", r->name, length);
    } else {
        fmt::format_to(it, "{}/{}", address, length);
    }
}

// SYNC_READ, SYNC_WRITE, BULK_READ, BULK_WRITE and the FAST reads: one entry per servo, as the
// records write them ("1:present_position/4", "2:goal_position=100").
void Dxl2Text::multi_text(uint8_t instruction, std::span<const uint8_t> p, Buf& out) const {
    auto it = fmt::appender(out);
    const auto ins = static_cast<Instruction>(instruction);
    const bool sync = ins == Instruction::sync_read || ins == Instruction::fast_sync_read ||
                      ins == Instruction::sync_write;
    const bool write = ins == Instruction::sync_write || ins == Instruction::bulk_write;
    if (json_) put(out, ",\"entries\":[");
    size_t i = sync ? 4 : 0;
    // Each entry: ID, then for BULK its ADDR(2) LEN(2); a short tail is no entry.
    for (size_t n = 0; i + (sync ? 1 : 5) <= p.size(); ++n) {
        const uint8_t id = p[i];
        const uint16_t address = sync ? le16(p, 0) : le16(p, i + 1);
        const uint16_t length = sync ? le16(p, 2) : le16(p, i + 3);
        i += sync ? 1 : 5;
        if (write && i + length > p.size()) break;  // the framer's CRC held, the layout did not
        if (json_) fmt::format_to(it, "{}{{\"id\":{},", n ? "," : "", id);
        else fmt::format_to(it, " {}:", id);
        if (write) {
            if (json_) fmt::format_to(it, "\"address\":{}", address);
            data_fields(id, address, p.subspan(i, length), out, false);
            i += length;
        } else {
            register_field(id, address, length, out);
        }
        if (json_) out.push_back('}');
    }
    if (json_) out.push_back(']');
}

void Dxl2Text::instruction(std::span<const uint8_t> packet, Buf& out) {
    auto it = fmt::appender(out);
    const dxl2::Frame f = frame_of(packet);
    const auto ins = dxl2::instruction_from_byte(f.instruction);
    const std::string_view name = ins ? dxl2::to_string(*ins) : "unknown";
    if (json_)
        fmt::format_to(it, ",\"protocol\":\"dxl2\",\"type\":\"instruction\",\"instruction\":\"{}\",\"id\":{}",
                       name, f.id);
    else
        fmt::format_to(it, "dxl2 {} id={}", name, f.id);
    const std::span<const uint8_t> p = f.params;
    const auto code = static_cast<Instruction>(f.instruction);
    if (code == Instruction::read && p.size() == 4) {
        put(out, json_ ? "," : " ");
        register_field(f.id, le16(p, 0), le16(p, 2), out);
    } else if ((code == Instruction::write || code == Instruction::reg_write) && p.size() >= 2) {
        data_fields(f.id, le16(p, 0), p.subspan(2), out);
    } else if (uint8_t(code) >= uint8_t(Instruction::sync_read) && code != Instruction::status) {
        multi_text(f.instruction, p, out);
    } else if (const std::string_view o = option_text(f.instruction, p); !o.empty()) {
        if (json_) fmt::format_to(it, ",\"option\":\"{}\"", o);
        else fmt::format_to(it, " {}", o);
    }
    remember(f.instruction, f.id, p);
}

void Dxl2Text::error_fields(uint8_t error, Buf& out) const {
    auto it = fmt::appender(out);
    if (json_)
        fmt::format_to(it, ",\"error\":{},\"error_text\":\"{}\",\"alert\":{}", error,
                       dxl2::error_text(error), dxl2::alert(error) ? "true" : "false");
    else
        fmt::format_to(it, " error={}", dxl2::error_text(error));
}

// The combined reply of a FAST read: one slot per servo, in the request's order.
void Dxl2Text::fast_reply(std::span<const uint8_t> packet, Buf& out) {
    auto it = fmt::appender(out);
    const dxl2::Frame f = frame_of(packet);
    std::array<uint16_t, 256> lengths{};
    for (size_t i = 0; i < asked_count_; ++i) lengths[i] = asked_[i].length;
    const auto slots = fast_ ? dxl2::fast_read_slots(f, std::span(lengths.data(), asked_count_))
                             : std::nullopt;
    if (json_) fmt::format_to(it, ",\"protocol\":\"dxl2\",\"type\":\"fast_read_reply\",\"id\":{}", f.id);
    else fmt::format_to(it, "dxl2 fast_read_reply id={}", f.id);
    if (!slots) {
        // No FAST read before it, or slots of other lengths: the bytes as they came.
        if (json_) put(out, ",\"params\":\"");
        else put(out, " (no fast read before it) params=");
        records::append_hex_bytes(out, f.params);
        if (json_) out.push_back('"');
        return;
    }
    if (json_) put(out, ",\"slots\":[");
    for (size_t i = 0; i < slots->size(); ++i) {
        const dxl2::Reply& r = (*slots)[i];
        if (json_) fmt::format_to(it, "{}{{\"id\":{}", i ? "," : "", r.id);
        else fmt::format_to(it, " [{}", r.id);
        error_fields(r.error, out);
        data_fields(r.id, asked_[i].address, r.data, out);
        out.push_back(json_ ? '}' : ']');
    }
    if (json_) out.push_back(']');
    asked_count_ = 0;
}

void Dxl2Text::status(std::span<const uint8_t> packet, Buf& out) {
    auto it = fmt::appender(out);
    if (packet[4] == dxl2::kBroadcastId) return fast_reply(packet, out);
    const dxl2::Frame f = frame_of(packet);
    const auto reply = dxl2::status_reply(f);
    if (json_) fmt::format_to(it, ",\"protocol\":\"dxl2\",\"type\":\"status\",\"id\":{}", f.id);
    else fmt::format_to(it, "dxl2 status id={}", f.id);
    if (!reply) return;
    error_fields(reply->error, out);
    const std::span<const uint8_t> d = reply->data;
    if (ping_ && d.size() == 3) {
        // PING's reply: model number (2 bytes) and firmware version.
        const uint16_t number = le16(d, 0);
        pinged_[f.id] = registry::servo_by_number(number);
        const std::string_view model = pinged_[f.id] ? std::string_view(pinged_[f.id]->name) : "unknown";
        if (json_)
            fmt::format_to(it, ",\"model_number\":{},\"model\":\"{}\",\"firmware\":{}", number, model, d[2]);
        else
            fmt::format_to(it, " model_number={} ({}) firmware={}", number, model, d[2]);
        return;
    }
    if (d.empty()) return;
    if (const Asked* a = asked_of(f.id); a && a->length == d.size() && !fast_) {
        data_fields(f.id, a->address, d, out);
        return;
    }
    if (json_) put(out, ",\"params\":\"");
    else put(out, " params=");
    records::append_hex_bytes(out, d);
    if (json_) out.push_back('"');
}

}  // namespace arm::text
