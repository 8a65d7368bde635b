#include "arm/protocol/dxl.hpp"

#include <stdexcept>

namespace arm::dxl {

std::string_view to_string(Instruction i) {
    switch (i) {
        case Instruction::ping: return "ping";
        case Instruction::read: return "read";
        case Instruction::write: return "write";
        case Instruction::reg_write: return "reg_write";
        case Instruction::action: return "action";
        case Instruction::reset: return "reset";
        case Instruction::sync_write: return "sync_write";
        case Instruction::bulk_read: return "bulk_read";
    }
    return "?";
}

std::optional<Instruction> instruction_from_byte(uint8_t code) {
    switch (code) {
        case uint8_t(Instruction::ping): case uint8_t(Instruction::read):
        case uint8_t(Instruction::write): case uint8_t(Instruction::reg_write):
        case uint8_t(Instruction::action): case uint8_t(Instruction::reset):
        case uint8_t(Instruction::sync_write): case uint8_t(Instruction::bulk_read):
            return static_cast<Instruction>(code);
        default: return std::nullopt;
    }
}

bool rx64_supports(Instruction i) { return i != Instruction::bulk_read; }

std::string_view error_bit_name(int bit) {
    return bit >= 0 && bit < 7 ? protocol::error_bit_name(kErrorBits, uint8_t(1u << bit)) : std::string_view{};
}

std::string error_names(uint8_t error) { return protocol::join_error_names(kErrorBits, error); }

void append_packet(Bytes& out, uint8_t id, uint8_t code, std::span<const uint8_t> params) {
    if (params.size() > kMaxParams)
        throw std::invalid_argument("dxl packet: more than 244 parameter bytes");
    if (id == kHeader) throw std::invalid_argument("dxl packet: id 0xFF is not an id");
    const auto len = static_cast<uint8_t>(params.size() + 2);
    const size_t covered_from = out.size() + 2;  // the checksum covers ID .. last parameter
    const uint8_t head[] = {kHeader, kHeader, id, len, code};
    out.insert(out.end(), std::begin(head), std::end(head));
    out.insert(out.end(), params.begin(), params.end());
    out.push_back(checksum(std::span<const uint8_t>(out).subspan(covered_from)));
}

Bytes packet(uint8_t id, uint8_t code, std::span<const uint8_t> params) {
    Bytes out;
    out.reserve(params.size() + kMinPacketSize);
    append_packet(out, id, code, params);
    return out;
}

Bytes ping(uint8_t id) { return packet(id, uint8_t(Instruction::ping), {}); }

Bytes read(uint8_t id, uint8_t address, uint8_t length) {
    const uint8_t p[] = {address, length};
    return packet(id, uint8_t(Instruction::read), p);
}

namespace {
Bytes addressed(uint8_t id, Instruction ins, uint8_t address, std::span<const uint8_t> data) {
    Bytes params;
    params.reserve(data.size() + 1);
    params.push_back(address);
    params.insert(params.end(), data.begin(), data.end());
    return packet(id, uint8_t(ins), params);
}
}  // namespace

Bytes write(uint8_t id, uint8_t address, std::span<const uint8_t> data) {
    return addressed(id, Instruction::write, address, data);
}
Bytes reg_write(uint8_t id, uint8_t address, std::span<const uint8_t> data) {
    return addressed(id, Instruction::reg_write, address, data);
}
Bytes action(uint8_t id) { return packet(id, uint8_t(Instruction::action), {}); }
Bytes reset(uint8_t id) { return packet(id, uint8_t(Instruction::reset), {}); }
Bytes status(uint8_t id, uint8_t error, std::span<const uint8_t> params) {
    return packet(id, error, params);
}

std::array<uint8_t, 2> le_bytes(uint16_t value) {
    return {static_cast<uint8_t>(value & 0xFF), static_cast<uint8_t>(value >> 8)};
}

void append_sync_write(Bytes& out, uint8_t address, uint8_t data_length,
                       std::span<const uint8_t> id_and_data) {
    if (data_length == 0 || id_and_data.size() % (1u + data_length) != 0)
        throw std::invalid_argument("sync_write: parameters are not whole {ID data} entries");
    if (id_and_data.size() + 2 > kMaxParams)
        throw std::invalid_argument("sync_write: packet longer than 250 bytes");
    const auto len = static_cast<uint8_t>(id_and_data.size() + 4);
    const size_t covered_from = out.size() + 2;  // the checksum covers ID .. last parameter
    const uint8_t head[] = {kHeader, kHeader, kBroadcastId, len, uint8_t(Instruction::sync_write),
                            address, data_length};
    out.insert(out.end(), std::begin(head), std::end(head));
    out.insert(out.end(), id_and_data.begin(), id_and_data.end());
    out.push_back(checksum(std::span<const uint8_t>(out).subspan(covered_from)));
}

Bytes sync_write(uint8_t address, uint8_t data_length, std::span<const SyncWriteEntry> entries) {
    Bytes flat;
    for (const auto& e : entries) {
        if (e.data.size() != data_length)
            throw std::invalid_argument("sync_write: entry data length differs from data_length");
        flat.push_back(e.id);
        flat.insert(flat.end(), e.data.begin(), e.data.end());
    }
    Bytes out;
    append_sync_write(out, address, data_length, flat);
    return out;
}

Bytes bulk_read(std::span<const BulkReadEntry> entries) {
    Bytes params{0x00};
    for (const auto& e : entries) {
        params.push_back(e.length);
        params.push_back(e.id);
        params.push_back(e.address);
    }
    return packet(kBroadcastId, uint8_t(Instruction::bulk_read), params);
}

std::string_view to_string(ParseStatus s) {
    switch (s) {
        case ParseStatus::ok: return "ok";
        case ParseStatus::need_more: return "truncated";
        case ParseStatus::bad_header: return "no FF FF header";
        case ParseStatus::bad_id: return "id FF";
        case ParseStatus::bad_length: return "length outside 2..246";
        case ParseStatus::bad_checksum: return "bad checksum";
        case ParseStatus::bad_instruction: return "undefined instruction";
        case ParseStatus::bad_parameters: return "parameter count does not fit the instruction";
        case ParseStatus::bad_error_byte: return "status error byte with bit 7 set or broadcast id";
    }
    return "?";
}

namespace {

ParseStatus parse_status_of(protocol::FfFrame f) {
    switch (f) {
        case protocol::FfFrame::ok: return ParseStatus::ok;
        case protocol::FfFrame::need_more: return ParseStatus::need_more;
        case protocol::FfFrame::bad_header: return ParseStatus::bad_header;
        case protocol::FfFrame::bad_id: return ParseStatus::bad_id;
        case protocol::FfFrame::bad_length: return ParseStatus::bad_length;
        case protocol::FfFrame::bad_checksum: return ParseStatus::bad_checksum;
    }
    return ParseStatus::bad_header;
}

}  // namespace

ParseResult parse_frame(std::span<const uint8_t> b) {
    ParseResult r;
    const auto f = protocol::check_ff_frame(b, {kMinLength, kMaxLength, true});
    r.status = parse_status_of(f.status);
    if (f.status != protocol::FfFrame::ok && f.status != protocol::FfFrame::bad_checksum) return r;
    PacketView& p = r.packet;
    p.id = b[2];
    p.length = b[3];
    p.code = b[4];
    p.params = b.subspan(5, p.length - 2);
    p.checksum = b[f.size - 1];
    p.bytes = b.first(f.size);
    r.expected_checksum = f.expected_checksum;
    return r;
}

ParseStatus check_instruction(const PacketView& p) {
    if (!instruction_from_byte(p.code)) return ParseStatus::bad_instruction;
    return instruction_fits(p.id, p.code, p.params) ? ParseStatus::ok : ParseStatus::bad_parameters;
}

ParseStatus check_status(const PacketView& p) {
    return status_fits(p.id, p.code) ? ParseStatus::ok : ParseStatus::bad_error_byte;
}

ParseResult parse_instruction(std::span<const uint8_t> bytes) {
    ParseResult r = parse_frame(bytes);
    if (r.status == ParseStatus::ok) r.status = check_instruction(r.packet);
    return r;
}

ParseResult parse_status(std::span<const uint8_t> bytes) {
    ParseResult r = parse_frame(bytes);
    if (r.status == ParseStatus::ok) r.status = check_status(r.packet);
    return r;
}

SyncWriteView sync_write_view(const PacketView& p) {
    SyncWriteView v;
    if (p.params.size() < 2) return v;
    v.address = p.params[0];
    v.data_length = p.params[1];
    v.entries = p.params.subspan(2);
    v.count = v.data_length ? v.entries.size() / (1u + v.data_length) : 0;
    return v;
}

BulkReadView bulk_read_view(const PacketView& p) {
    BulkReadView v;
    if (p.params.empty()) return v;
    v.entries = p.params.subspan(1);
    v.count = v.entries.size() / 3;
    return v;
}

bool expects_reply(const PacketView& p) {
    if (p.id == kBroadcastId) return p.code == uint8_t(Instruction::bulk_read);
    return p.code != uint8_t(Instruction::action);
}

std::optional<StatusShape> status_shape(const PacketView& p) {
    if (p.id == kBroadcastId) return std::nullopt;
    switch (static_cast<Instruction>(p.code)) {
        case Instruction::ping: return StatusShape{p.id, 0, 0};
        case Instruction::read: return StatusShape{p.id, p.params[1], 1};
        case Instruction::sync_write:
        case Instruction::bulk_read: return std::nullopt;
        default: return StatusShape{p.id, 0, 2};
    }
}

}  // namespace arm::dxl
