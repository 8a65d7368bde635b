#include "arm/protocol/dxl2_text.hpp"

#include <string>

#include "arm/protocol/dxl2.hpp"
#include "arm/records/hex_line.hpp"
#include "arm/registry/registry.hpp"
#include "protocol/text_put.hpp"

namespace arm::text {

namespace {

using Buf = fmt::memory_buffer;
using dxl2::Instruction;

uint16_t le16(std::span<const uint8_t> b, size_t i) { return uint16_t(b[i] | (b[i + 1] << 8)); }

using put_text::put;
using put_text::put_fixed;
using put_text::put_hex2;
using put_text::put_i;
using put_text::put_u;

// Each instruction byte's name ("unknown" for codes 2.0 does not define), from dxl2's table once.
std::string_view instruction_name(uint8_t code) {
    static const std::array<std::string_view, 256> kNames = [] {
        std::array<std::string_view, 256> names{};
        for (size_t c = 0; c < names.size(); ++c) {
            const auto ins = dxl2::instruction_from_byte(uint8_t(c));
            names[c] = ins ? dxl2::to_string(*ins) : "unknown";
        }
        return names;
    }();
    return kNames[code];
}

// Each error byte's text (dxl2::error_text), made once instead of once per status.
std::string_view error_text(uint8_t error) {
    static const std::array<std::string, 256> kTexts = [] {
        std::array<std::string, 256> texts;
        for (size_t e = 0; e < texts.size(); ++e) texts[e] = dxl2::error_text(uint8_t(e));
        return texts;
    }();
    return kTexts[error];
}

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

Dxl2Text::Dxl2Text(bool json, const registry::ServoModel* servo) : json_(json) { servo_ = index_of(servo); }

const registry::RegisterIndex* Dxl2Text::index_of(const registry::ServoModel* model) {
    if (!model) return nullptr;
    for (const auto& index : indexes_)
        if (&index->model() == model) return index.get();
    indexes_.push_back(std::make_shared<const registry::RegisterIndex>(*model));
    return indexes_.back().get();
}

const registry::RegisterIndex* Dxl2Text::registers_of(uint8_t id) const { return servo_ ? servo_ : pinged_[id]; }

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
    const registry::RegisterIndex* s = registers_of(id);
    if (json_) put(out, ",\"fields\":[");
    for (size_t i = 0; i < data.size();) {
        const unsigned a = address + i;
        const registry::RegisterIndex::Entry* e = s ? s->at(a) : nullptr;
        const registry::Register* r = e ? e->reg : nullptr;
        const bool whole = r && i + r->size <= data.size();
        const auto bytes = data.subspan(i, whole ? r->size : 1);
        const auto value = whole ? registry::decode_value(*r, bytes) : std::nullopt;
        const auto physical = value ? e->physical(*value) : std::nullopt;
        if (json_) {
            if (i) out.push_back(',');
            put(out, "{\"address\":");
            put_u(out, a);
            if (value) {
                put(out, ",\"name\":\"");
                put(out, r->name);
                put(out, "\",\"value\":");
                put_i(out, *value);
                if (physical) {
                    put(out, ",\"physical\":");
                    put_fixed<3>(out, *physical);
                    put(out, ",\"unit\":\"");
                    put(out, e->unit->symbol);
                    out.push_back('"');
                }
            } else {
                put(out, ",\"byte\":");
                put_u(out, bytes[0]);
            }
            out.push_back('}');
        } else {
            if (i || first_space) out.push_back(' ');
            if (value) {
                put(out, r->name);
                out.push_back('=');
                put_i(out, *value);
                if (physical) {
                    put(out, " (");
                    put_fixed<1>(out, *physical);
                    out.push_back(' ');
                    put(out, e->unit->symbol);
                    out.push_back(')');
                }
            } else {
                put(out, "byte");
                put_u(out, a);
                put(out, "=0x");
                put_hex2(out, bytes[0]);
            }
        }
        i += bytes.size();
    }
    if (json_) out.push_back(']');
}

// A read's register: "present_position/4" (JSON: address, register, length).
void Dxl2Text::register_field(uint8_t id, uint16_t address, uint16_t length, Buf& out) const {
    const registry::RegisterIndex* s = registers_of(id);
    const registry::RegisterIndex::Entry* e = s ? s->at(address) : nullptr;
    if (json_) {
        put(out, "\"address\":");
        put_u(out, address);
        put(out, ",\"length\":");
        put_u(out, length);
        if (e) {
            put(out, ",\"register\":\"");
            put(out, e->reg->name);
            out.push_back('"');
        }
        return;
    }
    if (e) put(out, e->reg->name);
    else put_u(out, address);
    out.push_back('/');
    put_u(out, length);
}

// SYNC_READ, SYNC_WRITE, BULK_READ, BULK_WRITE and the FAST reads: one entry per servo, as the
// records write them ("1:present_position/4", "2:goal_position=100").
void Dxl2Text::multi_text(uint8_t instruction, std::span<const uint8_t> p, Buf& out) const {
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
        if (json_) {
            put(out, n ? ",{\"id\":" : "{\"id\":");
            put_u(out, id);
            out.push_back(',');
        } else {
            out.push_back(' ');
            put_u(out, id);
            out.push_back(':');
        }
        if (write) {
            if (json_) {
                put(out, "\"address\":");
                put_u(out, address);
            }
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
    const dxl2::PacketView f = dxl2::view_packet(packet, scratch_);
    const std::string_view name = instruction_name(f.instruction);
    if (json_) {
        put(out, ",\"protocol\":\"dxl2\",\"type\":\"instruction\",\"instruction\":\"");
        put(out, name);
        put(out, "\",\"id\":");
    } else {
        put(out, "dxl2 ");
        put(out, name);
        put(out, " id=");
    }
    put_u(out, f.id);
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
        put(out, json_ ? ",\"option\":\"" : " ");
        put(out, o);
        if (json_) out.push_back('"');
    }
    remember(f.instruction, f.id, p);
}

void Dxl2Text::error_fields(uint8_t error, Buf& out) const {
    if (json_) {
        put(out, ",\"error\":");
        put_u(out, error);
        put(out, ",\"error_text\":\"");
        put(out, error_text(error));
        put(out, dxl2::alert(error) ? "\",\"alert\":true" : "\",\"alert\":false");
    } else {
        put(out, " error=");
        put(out, error_text(error));
    }
}

// The combined reply of a FAST read: one slot per servo, in the request's order.
void Dxl2Text::fast_reply(std::span<const uint8_t> packet, Buf& out) {
    const dxl2::PacketView f = dxl2::view_packet(packet, scratch_);
    std::array<uint16_t, 256> lengths;
    for (size_t i = 0; i < asked_count_; ++i) lengths[i] = asked_[i].length;
    const bool fits = fast_ && f.is_fast_read_reply() &&
                      dxl2::fast_read_slot_views(f.params, std::span(lengths.data(), asked_count_), slots_);
    put(out, json_ ? ",\"protocol\":\"dxl2\",\"type\":\"fast_read_reply\",\"id\":" : "dxl2 fast_read_reply id=");
    put_u(out, f.id);
    if (!fits) {
        // No FAST read before it, or slots of other lengths: the bytes as they came.
        if (json_) put(out, ",\"params\":\"");
        else put(out, " (no fast read before it) params=");
        records::append_hex_bytes(out, f.params);
        if (json_) out.push_back('"');
        return;
    }
    if (json_) put(out, ",\"slots\":[");
    for (size_t i = 0; i < asked_count_; ++i) {
        const dxl2::ReplyView& r = slots_[i];
        if (json_) put(out, i ? ",{\"id\":" : "{\"id\":");
        else put(out, " [");
        put_u(out, r.id);
        error_fields(r.error, out);
        data_fields(r.id, asked_[i].address, r.data, out);
        out.push_back(json_ ? '}' : ']');
    }
    if (json_) out.push_back(']');
    asked_count_ = 0;
}

void Dxl2Text::status(std::span<const uint8_t> packet, Buf& out) {
    if (packet[4] == dxl2::kBroadcastId) return fast_reply(packet, out);
    const dxl2::PacketView f = dxl2::view_packet(packet, scratch_);
    put(out, json_ ? ",\"protocol\":\"dxl2\",\"type\":\"status\",\"id\":" : "dxl2 status id=");
    put_u(out, f.id);
    // dxl2::status_reply's test: a status with its error byte.
    if (!f.is_status() || f.params.empty()) return;
    const uint8_t error = f.params[0];
    const std::span<const uint8_t> d = f.params.subspan(1);
    error_fields(error, out);
    if (ping_ && d.size() == 3) {
        // PING's reply: model number (2 bytes) and firmware version.
        const uint16_t number = le16(d, 0);
        const registry::ServoModel* m = registry::servo_by_number(number);
        pinged_[f.id] = index_of(m);
        const std::string_view model = m ? std::string_view(m->name) : "unknown";
        put(out, json_ ? ",\"model_number\":" : " model_number=");
        put_u(out, number);
        put(out, json_ ? ",\"model\":\"" : " (");
        put(out, model);
        put(out, json_ ? "\",\"firmware\":" : ") firmware=");
        put_u(out, d[2]);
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
