#include "arm/protocol/dc.hpp"

#include <stdexcept>

namespace arm::dc {

std::string_view to_string(Instr i) { return i == Instr::write ? "write" : "read"; }

std::string_view error_bit_name(int bit) {
    return bit >= 0 && bit < 7 ? protocol::error_bit_name(kErrorBits, uint8_t(1u << bit)) : std::string_view{};
}

std::string error_names(uint8_t err) { return protocol::join_error_names(kErrorBits, err); }

int arm_of_id(int id) {
    if (id >= 1 && id <= 6) return 1;
    if (id >= 7 && id <= 12) return 2;
    return 0;
}

std::string_view to_string(Error e) {
    switch (e) {
        case Error::ok: return "ok";
        case Error::need_more: return "truncated";
        case Error::bad_start: return "no start code";
        case Error::bad_id: return "id outside 1..12";
        case Error::bad_length: return "length does not fit the instruction";
        case Error::bad_checksum: return "bad checksum";
        case Error::bad_instruction: return "unknown instruction";
        case Error::bad_enable: return "EN not 0 or 1";
        case Error::position_range: return "position above 720";
        case Error::speed_range: return "speed above 127";
        case Error::bad_error_byte: return "status error byte with bit 7 set";
        case Error::bad_arm: return "ARM not 1 or 2";
        case Error::bad_count: return "N not 1..6";
        case Error::bad_jid: return "JID outside the arm";
        case Error::repeated_jid: return "JID repeated";
    }
    return "?";
}

namespace {

// Appends the checksum over out[start..]: ID .. last parameter (joint) or ARM .. last (arm).
void push_checksum(Bytes& out, size_t start) {
    out.push_back(checksum(std::span<const uint8_t>(out).subspan(start)));
}

void check_fields(const JointCommand& c) {
    if (c.instr != Instr::write) return;
    if (c.enable > 1) throw std::invalid_argument("dc: EN must be 0 or 1");
    if (c.speed > kSpeedMax) throw std::invalid_argument("dc: speed above 127");
    if (c.position > kPositionMax) throw std::invalid_argument("dc: position above 720");
}

}  // namespace

void append_joint_request(Bytes& out, const JointCommand& c) {
    if (!(c.id >= kMinId && c.id <= kMaxId) && c.id != kBroadcastId)
        throw std::invalid_argument("dc: joint id outside 1..12 and not broadcast");
    check_fields(c);
    const size_t start = out.size() + 2;
    out.push_back(kHeader);
    out.push_back(kHeader);
    out.push_back(c.id);
    if (c.instr == Instr::write) {
        const uint8_t body[] = {kWriteLength, uint8_t(Instr::write), c.enable, c.speed, uint8_t(c.position & 0xFF),
                                uint8_t(c.position >> 8)};
        out.insert(out.end(), std::begin(body), std::end(body));
    } else {
        out.push_back(kReadLength);
        out.push_back(uint8_t(Instr::read));
    }
    push_checksum(out, start);
}

Bytes joint_write(uint8_t id, uint8_t enable, uint8_t speed, uint16_t position) {
    Bytes b;
    append_joint_request(b, {id, Instr::write, enable, speed, position});
    return b;
}

Bytes joint_read(uint8_t id) {
    Bytes b;
    append_joint_request(b, {id, Instr::read, 0, 0, 0});
    return b;
}

void append_status(Bytes& out, const JointStatus& s) {
    if (!(s.id >= kMinId && s.id <= kMaxId)) throw std::invalid_argument("dc: status id outside 1..12");
    if (s.error & protocol::kErrorByteReserved) throw std::invalid_argument("dc: status error bit 7");
    if (s.position && *s.position > kPositionMax) throw std::invalid_argument("dc: position above 720");
    const size_t start = out.size() + 2;
    out.push_back(kHeader);
    out.push_back(kHeader);
    out.push_back(s.id);
    out.push_back(s.position ? kStatusWithPositionLength : kStatusLength);
    out.push_back(s.error);
    if (s.position) {
        out.push_back(uint8_t(*s.position & 0xFF));
        out.push_back(uint8_t(*s.position >> 8));
    }
    push_checksum(out, start);
}

Bytes status(const JointStatus& s) {
    Bytes b;
    append_status(b, s);
    return b;
}

void append_arm_packet(Bytes& out, const ArmPacket& p) {
    if (p.arm != 1 && p.arm != 2) throw std::invalid_argument("dc: ARM must be 1 or 2");
    if (p.count < 1 || p.count > kMaxJoints) throw std::invalid_argument("dc: N must be 1..6");
    unsigned seen = 0;
    for (const auto& c : p.entries()) {
        if (arm_of_id(c.id) != p.arm) throw std::invalid_argument("dc: JID outside the arm");
        if (seen & (1u << c.id)) throw std::invalid_argument("dc: JID repeated");
        seen |= 1u << c.id;
        check_fields(c);
    }
    const size_t start = out.size() + 1;
    out.push_back(kStartCode);
    out.push_back(p.arm);
    out.push_back(p.count);
    for (const auto& c : p.entries()) {
        const bool w = c.instr == Instr::write;
        const uint8_t e[] = {c.id, uint8_t(c.instr), uint8_t(w ? c.enable : 0),
                             uint8_t(w ? c.speed : 0), uint8_t(w ? c.position & 0xFF : 0),
                             uint8_t(w ? c.position >> 8 : 0)};
        out.insert(out.end(), std::begin(e), std::end(e));
    }
    push_checksum(out, start);
}

Bytes arm_packet(const ArmPacket& p) {
    Bytes b;
    append_arm_packet(b, p);
    return b;
}

namespace {

// Whether all `total` bytes of a packet are there and its last byte is the checksum of the bytes
// from `covered_from` on; fills size and the checksum expected.
template <class T>
bool whole_and_summed(std::span<const uint8_t> b, size_t total, size_t covered_from, Decoded<T>& d) {
    if (b.size() < total) {
        d.error = Error::need_more;
        return false;
    }
    d.size = total;
    d.expected_checksum = checksum(b.subspan(covered_from, total - 1 - covered_from));
    if (d.expected_checksum != b[total - 1]) {
        d.error = Error::bad_checksum;
        return false;
    }
    return true;
}

Error error_of(protocol::FfFrame f) {
    switch (f) {
        case protocol::FfFrame::ok: return Error::ok;
        case protocol::FfFrame::need_more: return Error::need_more;
        case protocol::FfFrame::bad_header:
        case protocol::FfFrame::bad_id: return Error::bad_start;  // no ID rule here: never given
        case protocol::FfFrame::bad_length: return Error::bad_length;
        case protocol::FfFrame::bad_checksum: return Error::bad_checksum;
    }
    return Error::bad_start;
}

// The frame shared with Dynamixel 1.0 (ff_frame.hpp); fills size and checksum. The longest DC
// joint packet has LEN 6 (WRITE), the shortest 2 (READ: INSTR and nothing else).
template <class T>
bool frame(std::span<const uint8_t> b, Decoded<T>& d) {
    const auto f = protocol::check_ff_frame(b, {kReadLength, kWriteLength, false});
    d.error = error_of(f.status);
    if (f.status == protocol::FfFrame::ok || f.status == protocol::FfFrame::bad_checksum) {
        d.size = f.size;
        d.expected_checksum = f.expected_checksum;
    }
    return d.ok();
}

uint16_t le16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }

}  // namespace

Decoded<JointCommand> decode_joint_request(std::span<const uint8_t> b) {
    Decoded<JointCommand> d;
    if (!frame(b, d)) return d;
    const uint8_t id = b[2], len = b[3], ins = b[4];
    d.value.id = id;
    if (!(is_joint_id(id) || id == kBroadcastId)) {
        d.error = Error::bad_id;
        return d;
    }
    if (ins == uint8_t(Instr::write)) {
        if (len != kWriteLength) {
            d.error = Error::bad_length;
            return d;
        }
        d.value.instr = Instr::write;
        d.value.enable = b[5];
        d.value.speed = b[6];
        d.value.position = le16(&b[7]);
        if (d.value.enable > 1)
            d.error = Error::bad_enable;
        else if (d.value.position > kPositionMax)
            d.error = Error::position_range;
        else if (d.value.speed > kSpeedMax)
            d.error = Error::speed_range;
        else
            d.error = Error::ok;
        return d;
    }
    if (ins == uint8_t(Instr::read)) {
        d.value.instr = Instr::read;
        d.value.enable = d.value.speed = 0;
        d.value.position = 0;
        d.error = len == kReadLength ? Error::ok : Error::bad_length;
        return d;
    }
    d.error = Error::bad_instruction;
    return d;
}

Decoded<JointStatus> decode_status(std::span<const uint8_t> b) {
    Decoded<JointStatus> d;
    if (!frame(b, d)) return d;
    const uint8_t id = b[2], len = b[3];
    d.value.id = id;
    d.value.error = b[4];
    if (!is_joint_id(id)) {
        d.error = Error::bad_id;
        return d;
    }
    if (len != kStatusLength && len != kStatusWithPositionLength) {
        d.error = Error::bad_length;
        return d;
    }
    if (b[4] & protocol::kErrorByteReserved) {
        d.error = Error::bad_error_byte;
        return d;
    }
    if (len == kStatusWithPositionLength) {
        d.value.position = le16(&b[5]);
        if (*d.value.position > kPositionMax) {
            d.error = Error::position_range;
            return d;
        }
    }
    d.error = Error::ok;
    return d;
}

namespace {

// The framing of 05 ARM N {6 bytes} x N CKS: start code, ARM, N, the size and the checksum.
bool frame_arm_packet(std::span<const uint8_t> b, Decoded<ArmPacket>& d) {
    if (b.empty() || b[0] != kStartCode) {
        d.error = Error::bad_start;
        return false;
    }
    if (b.size() < 2) {
        d.error = Error::need_more;
        return false;
    }
    if (b[1] != 1 && b[1] != 2) {
        d.error = Error::bad_arm;
        return false;
    }
    if (b.size() < 3) {
        d.error = Error::need_more;
        return false;
    }
    const uint8_t n = b[2];
    if (n < 1 || n > kMaxJoints) {
        d.error = Error::bad_count;
        return false;
    }
    return whole_and_summed(b, 4 + kArmEntrySize * n, 1, d);  // the sum covers ARM .. last entry
}

// One entry JID INSTR EN SPEED POS_L POS_H of an arm packet into `c`; `seen` holds a bit per JID
// named before. Error::ok when the entry holds.
Error decode_arm_entry(const uint8_t* e, uint8_t arm, unsigned& seen, JointCommand& c) {
    c.id = e[0];
    if (arm_of_id(c.id) != arm) return Error::bad_jid;
    if (seen & (1u << c.id)) return Error::repeated_jid;
    seen |= 1u << c.id;
    if (e[1] > uint8_t(Instr::read)) return Error::bad_instruction;
    c.instr = static_cast<Instr>(e[1]);
    c.enable = e[2];
    c.speed = e[3];
    c.position = le16(&e[4]);
    if (c.instr == Instr::read) {
        // READ: the controllers ignore EN SPEED POS (docs/dc-protocol.md); decoded as 0 so
        // that equal packets compare equal by meaning.
        c.enable = c.speed = 0;
        c.position = 0;
        return Error::ok;
    }
    if (c.enable > 1) return Error::bad_enable;
    if (c.position > kPositionMax) return Error::position_range;
    if (c.speed > kSpeedMax) return Error::speed_range;
    return Error::ok;
}

}  // namespace

Decoded<ArmPacket> decode_arm_packet(std::span<const uint8_t> b) {
    Decoded<ArmPacket> d;
    if (!frame_arm_packet(b, d)) return d;
    d.value.arm = b[1];
    d.value.count = b[2];
    unsigned seen = 0;
    for (size_t i = 0; i < d.value.count; ++i) {
        d.error = decode_arm_entry(&b[3 + kArmEntrySize * i], d.value.arm, seen, d.value.joints[i]);
        if (d.error != Error::ok) return d;
    }
    d.error = Error::ok;
    return d;
}

uint8_t request_error_bits(std::span<const uint8_t> p) {
    if (p.size() < 6 || p[0] != kHeader || p[1] != kHeader || p.size() != size_t(p[3]) + 4)
        return 0;
    const size_t total = p.size();
    if (checksum(p.subspan(2, total - 3)) != p[total - 1]) return kErrChecksum;
    const uint8_t len = p[3], ins = p[4];
    if (ins == uint8_t(Instr::write)) {
        if (len != kWriteLength) return kErrLength;
        uint8_t e = 0;
        if (le16(&p[7]) > kPositionMax) e |= kErrPosition;
        if (p[6] > kSpeedMax) e |= kErrSpeed;
        return e;
    }
    if (ins == uint8_t(Instr::read)) return len == kReadLength ? 0 : kErrLength;
    return kErrInstruction;
}

}  // namespace arm::dc
