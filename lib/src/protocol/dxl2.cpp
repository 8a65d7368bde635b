#include "arm/protocol/dxl2.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <stdexcept>

namespace arm::dxl2 {

namespace {

// Where the fields sit in a packet [byte offsets from the first header byte].
constexpr size_t kIdAt = 4, kLengthAt = 5, kInstructionAt = 7, kParamsAt = 8;
constexpr size_t kCrcSize = 2;

struct InstructionName {
    Instruction instruction;
    std::string_view name;
};
constexpr InstructionName kInstructionNames[] = {
    {Instruction::ping, "ping"},
    {Instruction::read, "read"},
    {Instruction::write, "write"},
    {Instruction::reg_write, "reg_write"},
    {Instruction::action, "action"},
    {Instruction::factory_reset, "factory_reset"},
    {Instruction::reboot, "reboot"},
    {Instruction::clear, "clear"},
    {Instruction::control_table_backup, "control_table_backup"},
    {Instruction::status, "status"},
    {Instruction::sync_read, "sync_read"},
    {Instruction::sync_write, "sync_write"},
    {Instruction::fast_sync_read, "fast_sync_read"},
    {Instruction::bulk_read, "bulk_read"},
    {Instruction::bulk_write, "bulk_write"},
    {Instruction::fast_bulk_read, "fast_bulk_read"},
};

// Indexed by ErrorNumber.
constexpr std::string_view kErrorNumberNames[] = {
    "none", "result_fail", "instruction", "crc", "data_range", "data_length", "data_limit", "access",
};

void append_u16(Bytes& out, uint16_t v) {
    out.push_back(static_cast<uint8_t>(v & 0xFF));
    out.push_back(static_cast<uint8_t>(v >> 8));
}

uint16_t u16_at(std::span<const uint8_t> bytes, size_t at) {
    return static_cast<uint16_t>(bytes[at] | (bytes[at + 1] << 8));
}

// The header, id and LEN of a packet whose LEN field is `length`.
void append_head(Bytes& out, uint8_t id, uint16_t length) {
    out.insert(out.end(), kHeader.begin(), kHeader.end());
    out.push_back(id);
    append_u16(out, length);
}

void append_crc(Bytes& out, size_t packet_start) {
    const auto packet = std::span<const uint8_t>(out).subspan(packet_start);
    append_u16(out, crc16(packet));
}

Bytes address_and_length(uint16_t address, uint16_t length) {
    Bytes p;
    append_u16(p, address);
    append_u16(p, length);
    return p;
}

Bytes address_and_data(uint16_t address, std::span<const uint8_t> data) {
    Bytes p;
    append_u16(p, address);
    p.insert(p.end(), data.begin(), data.end());
    return p;
}

}  // namespace

std::string_view to_string(Instruction i) {
    for (const auto& entry : kInstructionNames)
        if (entry.instruction == i) return entry.name;
    return "?";
}

std::optional<Instruction> instruction_from_byte(uint8_t code) {
    for (const auto& entry : kInstructionNames)
        if (static_cast<uint8_t>(entry.instruction) == code) return entry.instruction;
    return std::nullopt;
}

std::string_view error_number_name(uint8_t number) {
    return number < std::size(kErrorNumberNames) ? kErrorNumberNames[number] : std::string_view{};
}

std::string error_text(uint8_t error) {
    const uint8_t number = error & 0x7F;
    const std::string_view name = error_number_name(number);
    const std::string what = name.empty() ? fmt::format("error_{:#04x}", number) : std::string(name);
    if (!alert(error)) return what;
    return number == 0 ? std::string("alert") : "alert|" + what;
}

namespace {

// CRC-16 with polynomial 0x8005, most significant bit first. kCrcTables[0][x] is what the eight
// shifts of x in the register's top byte XOR into it (built from the polynomial at compile time);
// kCrcTables[k][x] is the same x carried k bytes further, which lets four bytes be taken at once
// ("slicing"): the CRC is linear, so four lookups XORed give what four steps of one lookup do,
// with a dependency chain a quarter as long. The framer checks every 2.0 packet of a capture,
// at 1 GB/s wanted (docs/performance.md).
constexpr uint16_t kPolynomial = 0x8005;
using CrcTables = std::array<std::array<uint16_t, 256>, 4>;
constexpr CrcTables crc_tables() {
    CrcTables t{};
    for (int top = 0; top < 256; ++top) {
        uint16_t crc = static_cast<uint16_t>(top << 8);
        for (int bit = 0; bit < 8; ++bit)
            crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ kPolynomial)
                                 : static_cast<uint16_t>(crc << 1);
        t[0][size_t(top)] = crc;
    }
    for (size_t k = 1; k < t.size(); ++k)
        for (size_t x = 0; x < 256; ++x) {
            const uint16_t prev = t[k - 1][x];
            t[k][x] = static_cast<uint16_t>((prev << 8) ^ t[0][prev >> 8]);
        }
    return t;
}
constexpr CrcTables kCrcTables = crc_tables();

}  // namespace

uint16_t crc16(std::span<const uint8_t> bytes, uint16_t crc) {
    const auto& t = kCrcTables;
    size_t i = 0;
    for (; i + 4 <= bytes.size(); i += 4) {
        // The register XOR the first two bytes, then two bytes that meet a zero register.
        const uint16_t top = static_cast<uint16_t>(crc ^ ((bytes[i] << 8) | bytes[i + 1]));
        crc = static_cast<uint16_t>(t[3][top >> 8] ^ t[2][top & 0xFF] ^ t[1][bytes[i + 2]] ^
                                    t[0][bytes[i + 3]]);
    }
    for (; i < bytes.size(); ++i)
        crc = static_cast<uint16_t>((crc << 8) ^ t[0][((crc >> 8) ^ bytes[i]) & 0xFF]);
    return crc;
}

void append_stuffed(Bytes& out, std::span<const uint8_t> body) {
    int ff_run = 0;  // consecutive FF bytes just written
    for (uint8_t b : body) {
        out.push_back(b);
        if (b == kStuffing && ff_run >= 2) {
            out.push_back(kStuffing);
            ff_run = 0;
        } else {
            ff_run = b == 0xFF ? ff_run + 1 : 0;
        }
    }
}

namespace {

// Writes `body` without the FD after each FF FF FD to `out` (room for body.size() bytes);
// returns how many bytes it wrote. The one unstuffing of unstuffed() and view_packet().
size_t unstuff_into(std::span<const uint8_t> body, uint8_t* out) {
    size_t n = 0;
    int ff_run = 0;
    for (size_t i = 0; i < body.size(); ++i) {
        const uint8_t b = body[i];
        out[n++] = b;
        if (b == kStuffing && ff_run >= 2) {
            if (i + 1 < body.size() && body[i + 1] == kStuffing) ++i;  // the inserted FD
            ff_run = 0;
        } else {
            ff_run = b == 0xFF ? ff_run + 1 : 0;
        }
    }
    return n;
}

// Whether `body` holds FF FF FD anywhere, i.e. whether unstuffing could change it.
bool has_stuffing_pattern(std::span<const uint8_t> body) {
    for (size_t i = 2; i < body.size(); ++i)
        if (body[i] == kStuffing && body[i - 1] == 0xFF && body[i - 2] == 0xFF) return true;
    return false;
}

}  // namespace

Bytes unstuffed(std::span<const uint8_t> body) {
    Bytes out(body.size());
    out.resize(unstuff_into(body, out.data()));
    return out;
}

void append_packet(Bytes& out, uint8_t id, uint8_t code, std::span<const uint8_t> params) {
    if (id > kMaxId && id != kBroadcastId)
        throw std::invalid_argument(fmt::format("dxl2: {} is not a servo id or the broadcast id", id));
    // The instruction and the parameters are stuffed as one run: a pattern may straddle them.
    Bytes whole;
    whole.reserve(params.size() + 1);
    whole.push_back(code);
    whole.insert(whole.end(), params.begin(), params.end());
    Bytes body;
    body.reserve(whole.size() + whole.size() / 8);
    append_stuffed(body, whole);
    const size_t size = kParamsAt - 1 + body.size() + kCrcSize;
    if (size > kMaxPacketSize)
        throw std::invalid_argument(fmt::format("dxl2: a {}-byte packet exceeds {} bytes", size, kMaxPacketSize));
    const size_t start = out.size();
    append_head(out, id, static_cast<uint16_t>(body.size() + kCrcSize));
    out.insert(out.end(), body.begin(), body.end());
    append_crc(out, start);
}

Bytes packet(uint8_t id, Instruction instruction, std::span<const uint8_t> params) {
    Bytes out;
    append_packet(out, id, static_cast<uint8_t>(instruction), params);
    return out;
}

Bytes ping(uint8_t id) { return packet(id, Instruction::ping); }

Bytes read(uint8_t id, uint16_t address, uint16_t length) {
    return packet(id, Instruction::read, address_and_length(address, length));
}

Bytes write(uint8_t id, uint16_t address, std::span<const uint8_t> data) {
    return packet(id, Instruction::write, address_and_data(address, data));
}

Bytes reg_write(uint8_t id, uint16_t address, std::span<const uint8_t> data) {
    return packet(id, Instruction::reg_write, address_and_data(address, data));
}

Bytes action(uint8_t id) { return packet(id, Instruction::action); }

Bytes factory_reset(uint8_t id, FactoryResetOption option) {
    const uint8_t p[] = {static_cast<uint8_t>(option)};
    return packet(id, Instruction::factory_reset, p);
}

Bytes reboot(uint8_t id) { return packet(id, Instruction::reboot); }

Bytes clear_multi_turn(uint8_t id) {
    Bytes p = {0x01};
    p.insert(p.end(), kClearMultiTurnKey.begin(), kClearMultiTurnKey.end());
    return packet(id, Instruction::clear, p);
}

Bytes control_table_backup(uint8_t id, BackupOperation operation) {
    Bytes p = {static_cast<uint8_t>(operation)};
    p.insert(p.end(), kBackupKey.begin(), kBackupKey.end());
    return packet(id, Instruction::control_table_backup, p);
}

Bytes sync_read(uint16_t address, uint16_t length, std::span<const uint8_t> ids, bool fast) {
    Bytes p = address_and_length(address, length);
    p.insert(p.end(), ids.begin(), ids.end());
    return packet(kBroadcastId, fast ? Instruction::fast_sync_read : Instruction::sync_read, p);
}

Bytes sync_write(uint16_t address, uint16_t length, std::span<const SyncWriteEntry> entries) {
    Bytes p = address_and_length(address, length);
    for (const auto& e : entries) {
        if (e.data.size() != length)
            throw std::invalid_argument(fmt::format("dxl2: sync write of {} bytes given {} for id {}",
                                                    length, e.data.size(), e.id));
        p.push_back(e.id);
        p.insert(p.end(), e.data.begin(), e.data.end());
    }
    return packet(kBroadcastId, Instruction::sync_write, p);
}

Bytes bulk_read(std::span<const BulkReadEntry> entries, bool fast) {
    Bytes p;
    for (const auto& e : entries) {
        p.push_back(e.id);
        append_u16(p, e.address);
        append_u16(p, e.length);
    }
    return packet(kBroadcastId, fast ? Instruction::fast_bulk_read : Instruction::bulk_read, p);
}

Bytes bulk_write(std::span<const BulkWriteEntry> entries) {
    Bytes p;
    for (const auto& e : entries) {
        p.push_back(e.id);
        append_u16(p, e.address);
        append_u16(p, static_cast<uint16_t>(e.data.size()));
        p.insert(p.end(), e.data.begin(), e.data.end());
    }
    return packet(kBroadcastId, Instruction::bulk_write, p);
}

Bytes value_bytes(uint32_t value, int size) {
    Bytes out;
    for (int i = 0; i < size; ++i) out.push_back(static_cast<uint8_t>(value >> (8 * i)));
    return out;
}

std::string_view to_string(ParseStatus s) {
    switch (s) {
        case ParseStatus::ok: return "ok";
        case ParseStatus::incomplete: return "incomplete";
        case ParseStatus::no_header: return "no header";
        case ParseStatus::bad_length: return "bad length";
        case ParseStatus::bad_crc: return "bad CRC";
    }
    return "?";
}

ParseResult parse_packet(std::span<const uint8_t> bytes) {
    ParseResult r;
    for (size_t i = 0; i < kHeader.size() && i < bytes.size(); ++i)
        if (bytes[i] != kHeader[i]) {
            r.status = ParseStatus::no_header;
            return r;
        }
    if (bytes.size() < kInstructionAt) return r;  // incomplete, size not known yet
    const uint16_t length = u16_at(bytes, kLengthAt);
    const size_t size = kInstructionAt + length;
    if (length < kMinLength || size > kMaxPacketSize) {
        r.status = ParseStatus::bad_length;
        return r;
    }
    if (bytes.size() < size) {
        r.needed = size;
        return r;
    }
    Frame& f = r.frame;
    f.id = bytes[kIdAt];
    f.instruction = bytes[kInstructionAt];
    f.size = size;
    f.crc = u16_at(bytes, size - kCrcSize);
    f.expected_crc = crc16(bytes.first(size - kCrcSize));
    const auto params = bytes.subspan(kParamsAt, size - kParamsAt - kCrcSize);
    // The combined fast-read reply is sent without stuffing (e-manual, Fast Sync Read).
    f.params = f.is_fast_read_reply() ? Bytes(params.begin(), params.end()) : unstuffed(params);
    r.status = f.crc == f.expected_crc ? ParseStatus::ok : ParseStatus::bad_crc;
    return r;
}

PacketView view_packet(std::span<const uint8_t> bytes, std::array<uint8_t, kMaxPacketSize>& scratch) {
    // parse_packet's checks of the header and LEN, without its CRC.
    if (bytes.size() < kInstructionAt || !std::equal(kHeader.begin(), kHeader.end(), bytes.begin())) return {};
    const uint16_t length = u16_at(bytes, kLengthAt);
    const size_t size = kInstructionAt + length;
    if (length < kMinLength || size > kMaxPacketSize || bytes.size() < size) return {};
    PacketView v;
    v.id = bytes[kIdAt];
    v.instruction = bytes[kInstructionAt];
    v.params = bytes.subspan(kParamsAt, size - kParamsAt - kCrcSize);
    // The combined fast-read reply is sent without stuffing (e-manual, Fast Sync Read).
    if (!v.is_fast_read_reply() && has_stuffing_pattern(v.params))
        v.params = std::span<const uint8_t>(scratch.data(), unstuff_into(v.params, scratch.data()));
    return v;
}

std::optional<Reply> status_reply(const Frame& frame) {
    if (!frame.is_status() || frame.params.empty()) return std::nullopt;
    return Reply{frame.id, frame.params[0], Bytes(frame.params.begin() + 1, frame.params.end())};
}

bool fast_read_slot_views(std::span<const uint8_t> params, std::span<const uint16_t> lengths,
                          std::span<ReplyView> slots) {
    if (lengths.empty() || slots.size() < lengths.size()) return false;
    // Each slot: error, id, data, CRC (2); the last slot's CRC is the packet's, not in params.
    size_t want = 0;
    for (uint16_t l : lengths) want += 4 + l;
    if (params.size() + kCrcSize != want) return false;
    size_t at = 0;
    for (size_t i = 0; i < lengths.size(); ++i) {
        const auto p = params.subspan(at);
        slots[i] = ReplyView{p[1], p[0], p.subspan(2, lengths[i])};
        at += 4 + size_t(lengths[i]);
    }
    return true;
}

std::optional<std::vector<Reply>> fast_read_slots(const Frame& frame,
                                                  std::span<const uint16_t> lengths) {
    if (!frame.is_fast_read_reply()) return std::nullopt;
    std::vector<ReplyView> views(lengths.size());
    if (!fast_read_slot_views(frame.params, lengths, views)) return std::nullopt;
    std::vector<Reply> slots;
    for (const ReplyView& v : views) slots.push_back(Reply{v.id, v.error, Bytes(v.data.begin(), v.data.end())});
    return slots;
}

Bytes status(uint8_t id, uint8_t error, std::span<const uint8_t> data, bool stuff) {
    Bytes body = {static_cast<uint8_t>(Instruction::status), error};
    body.insert(body.end(), data.begin(), data.end());
    Bytes sent;
    if (stuff) {
        append_stuffed(sent, body);
    } else {
        sent = std::move(body);
    }
    Bytes out;
    append_head(out, id, static_cast<uint16_t>(sent.size() + kCrcSize));
    out.insert(out.end(), sent.begin(), sent.end());
    append_crc(out, 0);
    return out;
}

Bytes fast_read_reply(std::span<const Reply> replies) {
    size_t length = 1;  // INST
    for (const auto& r : replies) length += 4 + r.data.size();
    Bytes out;
    append_head(out, kBroadcastId, static_cast<uint16_t>(length));
    out.push_back(static_cast<uint8_t>(Instruction::status));
    for (const auto& r : replies) {
        out.push_back(r.error);
        out.push_back(r.id);
        out.insert(out.end(), r.data.begin(), r.data.end());
        // Each servo appends the CRC of everything on the line so far: the running CRC.
        append_crc(out, 0);
    }
    return out;
}

std::optional<uint32_t> value_of(std::span<const uint8_t> data) {
    if (data.size() != 1 && data.size() != 2 && data.size() != 4) return std::nullopt;
    uint32_t v = 0;
    for (size_t i = 0; i < data.size(); ++i) v |= static_cast<uint32_t>(data[i]) << (8 * i);
    return v;
}

}  // namespace arm::dxl2
