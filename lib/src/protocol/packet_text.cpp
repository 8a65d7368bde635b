#include "arm/protocol/packet_text.hpp"

#include <cmath>
#include <cstring>

#include "arm/base/units.hpp"
#include "arm/model/limits.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/records/hex_line.hpp"
#include "protocol/text_put.hpp"

namespace arm::text {

namespace {

using Buf = fmt::memory_buffer;

using put_text::put;
using put_text::put_u;

void put_json_string(Buf& out, std::string_view s) {
    out.push_back('"');
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out.push_back('\\');
            out.push_back(c);
        } else if (static_cast<unsigned char>(c) < 0x20) {
            fmt::format_to(fmt::appender(out), "\\u{:04x}", int(static_cast<unsigned char>(c)));
        } else {
            out.push_back(c);
        }
    }
    out.push_back('"');
}

void put_hex(Buf& out, std::span<const uint8_t> b) { records::append_hex_bytes(out, b); }

// The name of error bit `bit` from the protocol's table (dxl::kErrorBits, dc::kErrorBits);
// "bit7" for the reserved bit, which neither names.
std::string_view error_bit_text(int bit, bool dc) {
    static constexpr std::string_view kUnnamed[8] = {"bit0", "bit1", "bit2", "bit3",
                                                     "bit4", "bit5", "bit6", "bit7"};
    const std::string_view n = protocol::error_bit_name(dc ? std::span<const protocol::ErrorBitName>(dc::kErrorBits)
                                                           : std::span<const protocol::ErrorBitName>(dxl::kErrorBits),
                                                        uint8_t(1u << bit));
    return n.empty() ? kUnnamed[bit] : n;
}

// Error bit names joined by '|' without allocating (protocol::join_error_names' text); `dc`
// picks the DC protocol's names.
void put_errors(Buf& out, uint8_t err, bool dc) {
    if (err == 0) {
        put(out, "none");
        return;
    }
    bool first = true;
    for (int b = 0; b < 8; ++b) {
        if (!(err & (1u << b))) continue;
        if (!first) out.push_back('|');
        first = false;
        put(out, error_bit_text(b, dc));
    }
}

// Counters for --stats, one per packet kind.
enum KindIndex : size_t {
    kPing, kRead, kWrite, kRegWrite, kAction, kReset, kSyncWrite, kBulkRead, kDxlStatus,
    kDcWrite, kDcRead, kDcStatus, kDcArm, kDxl2Instruction, kDxl2Status, kKindCount
};
constexpr std::string_view kKindNames[kKindCount] = {
    "dxl ping", "dxl read", "dxl write", "dxl reg_write", "dxl action", "dxl reset",
    "dxl sync_write", "dxl bulk_read", "dxl status", "dc joint_write", "dc joint_read",
    "dc status", "dc arm", "dxl2 instruction", "dxl2 status"};

size_t dxl_kind_index(uint8_t code) {
    switch (code) {
        case uint8_t(dxl::Instruction::ping): return kPing;
        case uint8_t(dxl::Instruction::read): return kRead;
        case uint8_t(dxl::Instruction::write): return kWrite;
        case uint8_t(dxl::Instruction::reg_write): return kRegWrite;
        case uint8_t(dxl::Instruction::action): return kAction;
        case uint8_t(dxl::Instruction::reset): return kReset;
        case uint8_t(dxl::Instruction::sync_write): return kSyncWrite;
        default: return kBulkRead;
    }
}

uint16_t le16(std::span<const uint8_t> b, size_t i) { return uint16_t(b[i] | (b[i + 1] << 8)); }

// Tenths without fmt's format-string machinery: the decoder prints millions of them a second.
// `tenths` / 10 with one decimal; `plus` prints '+' for values >= 0 (DC positions).
void put_tenths(Buf& out, long tenths, bool plus = false) {
    if (tenths < 0) {
        out.push_back('-');
        tenths = -tenths;
    } else if (plus) {
        out.push_back('+');
    }
    put_u(out, uint64_t(tenths / 10));
    out.push_back('.');
    out.push_back(char('0' + tenths % 10));
}
// Rounded n / d for n >= 0, d > 0.
long div_round(long n, long d) { return (2 * n + d) / (2 * d); }
// A DC position in tenths of a degree from the zero position (0.5° per unit: docs/dc-protocol.md).
inline __attribute__((always_inline)) long dc_position_tenths(unsigned position) { return (long(position) - dc::kPositionZero) * 5; }
// " position=P (±D.D deg)", as every text line with a DC position shows it.
inline __attribute__((always_inline)) void put_dc_position(Buf& out, unsigned position) {
    put(out, " position=");
    put_u(out, position);
    put(out, " (");
    put_tenths(out, dc_position_tenths(position), true);
    put(out, " deg)");
}

// A register value in tenths of its unit, with integer arithmetic (the decoder prints millions
// of them a second), for the units with a plain factor; nullopt for the others (and for
// moving_speed 0, "full speed"), which dxl::format_unit words.
struct Tenths {
    long value;
    std::string_view unit;  //!< " deg", " rpm", ...
};
std::optional<Tenths> unit_tenths(const dxl::Register& r, int v) {
    namespace u = dxl::units;
    switch (r.unit) {
        case dxl::Unit::position:
            return Tenths{div_round(long(v) * 10 * u::position_range_deg, u::position_max), " deg"};
        case dxl::Unit::speed_rpm:
            if (r.address == dxl::addr::moving_speed && v == 0) return std::nullopt;
            return Tenths{div_round(long(v) * u::rpm_per_speed_unit_thousandths, 100), " rpm"};
        case dxl::Unit::torque: return Tenths{div_round(long(v) * 1000, u::position_max), " %"};
        case dxl::Unit::voltage: return Tenths{v, " V"};  // 0.1 V per unit
        default: return std::nullopt;
    }
}

// The unit text of a register value, as dxl::format_unit gives it; false when there is none.
bool put_unit(Buf& out, const dxl::Register& r, int v) {
    if (const auto t = unit_tenths(r, v)) {
        put_tenths(out, t->value);
        put(out, t->unit);
        return true;
    }
    const std::string u = dxl::format_unit(r, v);
    put(out, u);
    return !u.empty();
}


// A cursor into room reserved in the output buffer: the text fast path writes whole lines with
// plain stores and commits the size once per line.
struct Raw {
    char* p;
    void s(std::string_view v) {
        // Names and literals are short: overlapping fixed-size copies instead of a memcpy call
        // (never reads outside `v`).
        const char* q = v.data();
        const size_t n = v.size();
        if (n >= 8 && n <= 16) {
            uint64_t a, b;
            std::memcpy(&a, q, 8);
            std::memcpy(&b, q + n - 8, 8);
            std::memcpy(p, &a, 8);
            std::memcpy(p + n - 8, &b, 8);
        } else if (n >= 4 && n < 8) {
            uint32_t a, b;
            std::memcpy(&a, q, 4);
            std::memcpy(&b, q + n - 4, 4);
            std::memcpy(p, &a, 4);
            std::memcpy(p + n - 4, &b, 4);
        } else if (n < 4) {
            for (size_t i = 0; i < n; ++i) p[i] = q[i];
        } else {
            std::memcpy(p, q, n);
        }
        p += n;
    }
    void c(char ch) { *p++ = ch; }
    void u(unsigned v) {
        if (v < 10) {
            *p++ = char('0' + v);
            return;
        }
        if (v < 100) {
            p[0] = char('0' + v / 10);
            p[1] = char('0' + v % 10);
            p += 2;
            return;
        }
        if (v < 1000) {
            p[0] = char('0' + v / 100);
            p[1] = char('0' + v / 10 % 10);
            p[2] = char('0' + v % 10);
            p += 3;
            return;
        }
        int n = 0;
        for (unsigned t = v; t; t /= 10) ++n;
        for (int i = n - 1; i >= 0; --i, v /= 10) p[i] = char('0' + v % 10);
        p += n;
    }
    void tenths(long t, bool plus) {
        if (t < 0) {
            c('-');
            t = -t;
        } else if (plus) {
            c('+');
        }
        u(unsigned(t / 10));
        c('.');
        c(char('0' + t % 10));
    }
    // put_dc_position's text.
    __attribute__((always_inline)) void dc_position(unsigned position) {
        s(" position=");
        u(position);
        s(" (");
        tenths(dc_position_tenths(position), true);
        s(" deg)");
    }
    void push_back(char ch) { *p++ = ch; }
    void hex(std::span<const uint8_t> b) { records::append_hex_bytes(*this, b); }
    void errors(uint8_t err, bool dc) {
        if (err == 0) {
            s("none");
            return;
        }
        bool first = true;
        for (int b = 0; b < 8; ++b) {
            if (!(err & (1u << b))) continue;
            if (!first) c('|');
            first = false;
            s(error_bit_text(b, dc));
        }
    }
    // Register fields without a model, as Printer::dxl_fields writes them.
    void fields(uint8_t address, std::span<const uint8_t> data) {
        size_t i = 0;
        while (i < data.size()) {
            const unsigned a = address + i;
            const dxl::Register* r = a < 256 ? dxl::register_at(uint8_t(a)) : nullptr;
            c(' ');
            if (!r || i + r->size > data.size()) {
                s("byte");
                u(a);
                s("=0x");
                hex(data.subspan(i, 1));
                ++i;
                continue;
            }
            const int v = r->size == 2 ? le16(data, i) : data[i];
            s(r->name);
            c('=');
            u(unsigned(v));
            if (const auto t = unit_tenths(*r, v)) {
                s(" (");
                tenths(t->value, false);
                s(t->unit);
                c(')');
            } else if (r->unit != dxl::Unit::none) {
                const std::string t = dxl::format_unit(*r, v);
                s(" (");
                s(t);
                c(')');
            }
            i += r->size;
        }
    }
};

}  // namespace

Printer::Printer(Options opt)
    : opt_(opt), prefer_dc_(opt.model && opt.model->protocol == Protocol::dc), dxl2_(opt.json, opt.servo) {}

void Printer::angle(double rad, Buf& out) const {
    const double v = opt_.rad ? rad : rad_to_deg(rad);
    double r = std::round(v * std::pow(10.0, opt_.precision)) / std::pow(10.0, opt_.precision);
    if (r == 0) r = 0;  // never "-0.000"
    fmt::format_to(fmt::appender(out), "{:.{}f}", r, opt_.precision);
}

// The model's name of a device: "(joint 2 shoulder)" / "(gripper)"; nothing without a model.
void Printer::device(int id, bool dc, Buf& out) const {
    if (!opt_.model) return;
    const Model* m = opt_.model;
    if (dc && m->protocol == Protocol::dc) {
        const int arm = dc::arm_of_id(id);
        if (arm) m = &motion::model_for_side(*m, arm == 1 ? motion::Side::right : motion::Side::left);
    }
    auto j = joint_of_device(*m, id);
    if (!j) return;
    if (opt_.json) {
        if (*j >= 0)
            fmt::format_to(fmt::appender(out), ",\"joint\":{}", *j + 1);
        else
            put(out, ",\"joint\":\"gripper\"");
        return;
    }
    if (*j >= 0)
        fmt::format_to(fmt::appender(out), " (joint {} {})", *j + 1, m->joints[*j].name);
    else
        put(out, " (gripper)");
}

void Printer::prefix(const Origin& o, Direction d, Buf& out) const {
    if (opt_.json) {
        put(out, "{\"offset\":");
        put_u(out, o.offset);
        if (!o.timestamp.empty()) {
            put(out, ",\"timestamp\":");
            put_json_string(out, o.timestamp);
        }
        put(out, d == Direction::to_device     ? ",\"direction\":\"to_device\""
                 : d == Direction::from_device ? ",\"direction\":\"from_device\""
                                               : ",\"direction\":\"unknown\"");
        return;
    }
    if (!o.timestamp.empty()) {
        put(out, o.timestamp);
        out.push_back(' ');
    }
    out.push_back('@');
    put_u(out, o.offset);
    out.push_back(' ');
    put(out, d == Direction::to_device ? "> " : d == Direction::from_device ? "< " : "? ");
}

// Register fields of a Dynamixel write or read reply: `goal_position=512 (150.1 deg)`; with a
// model, positions of a known servo as the joint angle they mean.
void Printer::dxl_fields(uint8_t address, std::span<const uint8_t> data, int id, Buf& out) const {
    auto it = fmt::appender(out);
    size_t i = 0;
    const Actuator* act = nullptr;
    const BusDevice* dev = nullptr;
    if (opt_.model && opt_.model->protocol == Protocol::dynamixel1) {
        for (int j = 0; j < bus_joint_count(*opt_.model) && !act; ++j)
            for (const auto& d : opt_.model->joints[j].actuator.devices)
                if (d.id == id) act = &opt_.model->joints[j].actuator, dev = &d;
        for (const auto& d : opt_.model->gripper.actuator.devices)
            if (!act && d.id == id) act = &opt_.model->gripper.actuator, dev = &d;
    }
    if (opt_.json) put(out, ",\"fields\":{");
    bool first = true;
    while (i < data.size()) {
        const unsigned a = address + i;
        const dxl::Register* r = a < 256 ? dxl::register_at(uint8_t(a)) : nullptr;
        if (!opt_.json) out.push_back(' ');
        if (opt_.json && !first) out.push_back(',');
        first = false;
        if (!r || i + r->size > data.size()) {
            if (opt_.json)
                fmt::format_to(it, "\"byte{}\":{}", a, data[i]);
            else
                fmt::format_to(it, "byte{}=0x{:02X}", a, data[i]);
            ++i;
            continue;
        }
        const int v = r->size == 2 ? le16(data, i) : data[i];
        const bool is_pos = r->unit == dxl::Unit::position && r->size == 2 && act;
        if (opt_.json) {
            out.push_back('"');
            put(out, r->name);
            put(out, "\":");
            put_u(out, unsigned(v));
            if (r->unit != dxl::Unit::none) {
                put(out, ",\"");
                put(out, r->name);
                put(out, "_text\":\"");
                put_unit(out, *r, v);
                out.push_back('"');
            }
            if (is_pos) {
                put(out, ",\"");
                put(out, r->name);
                put(out, "_q\":");
                angle(raw_to_angle(*act, *dev, v), out);
            }
        } else {
            put(out, r->name);
            out.push_back('=');
            put_u(out, unsigned(v));
            if (is_pos) {
                put(out, " (q=");
                angle(raw_to_angle(*act, *dev, v), out);
                put(out, opt_.rad ? " rad)" : " deg)");
            } else if (r->unit != dxl::Unit::none) {
                put(out, " (");
                put_unit(out, *r, v);
                out.push_back(')');
            }
        }
        i += r->size;
    }
    if (opt_.json) out.push_back('}');
}

// With a model: the joint targets the request sets, from motion::targets_of_packet (the same
// function arm-send's safety checks use).
void Printer::targets(std::span<const uint8_t> b, Buf& out) const {
    if (!opt_.model) return;
    auto r = motion::targets_of_packet(*opt_.model, b);
    if (!r.targets.moves() && r.ok()) return;
    auto it = fmt::appender(out);
    if (opt_.json) {
        put(out, ",\"targets\":{\"q\":[");
        for (int i = 0; i < joint_count(*opt_.model); ++i) {
            if (i) out.push_back(',');
            if (r.targets.q[i])
                angle(*r.targets.q[i], out);
            else
                put(out, "null");
        }
        put(out, "],\"gripper\":");
        if (r.targets.gripper)
            angle(*r.targets.gripper, out);
        else
            put(out, "null");
        put(out, opt_.rad ? ",\"unit\":\"rad\"" : ",\"unit\":\"deg\"");
        if (!r.ok()) {
            put(out, ",\"error\":");
            put_json_string(out, r.error);
        }
        out.push_back('}');
        return;
    }
    put(out, " targets:");
    for (int i = 0; i < joint_count(*opt_.model); ++i) {
        if (!r.targets.q[i]) continue;
        fmt::format_to(it, " q{}=", i + 1);
        angle(*r.targets.q[i], out);
    }
    if (r.targets.gripper) {
        put(out, " gripper=");
        angle(*r.targets.gripper, out);
    }
    put(out, opt_.rad ? " rad" : " deg");
    if (!r.ok()) fmt::format_to(it, " (error: {})", r.error);
}

Printer::Kind Printer::classify(const stream::Event& ev, Direction known) {
    const uint8_t r = ev.readings;
    if (r & stream::kDcArm) {
        prefer_dc_ = true;
        return Kind::dc_arm;
    }
    const bool dxl_req = r & stream::kDxlInstruction, dc_req = r & stream::kDcRequest;
    const bool dxl_sts = r & stream::kDxlStatus, dc_sts = r & stream::kDcStatus;
    // Direction first. docs/dc-protocol.md: a packet that directly follows a request to the same id
    // that expects a reply is the reply.
    bool reply;
    if (known != Direction::unknown) {
        reply = known == Direction::from_device;
    } else {
        const bool expected = expected_len_ > 0 && expected_[expected_head_] == ev.bytes[2];
        reply = (expected && (dxl_sts || dc_sts)) || !(dxl_req || dc_req);
    }
    if (reply && !(dxl_sts || dc_sts)) reply = false;   // the capture says reply, the bytes cannot be
    if (!reply && !(dxl_req || dc_req)) reply = true;
    // Then the protocol: a packet only one protocol reads decides the capture's protocol from
    // then on; a reply is read in the protocol of the request it answers.
    bool dc;
    if (reply) {
        const bool expected = expected_len_ > 0 && expected_[expected_head_] == ev.bytes[2];
        dc = dc_sts && (!dxl_sts || (expected ? expected_dc_ : prefer_dc_));
    } else {
        dc = dc_req && (!dxl_req || prefer_dc_);
        if (dc_req != dxl_req) prefer_dc_ = dc_req;
    }
    if (reply) return dc ? Kind::dc_status : Kind::dxl_status;
    return dc ? Kind::dc_request : Kind::dxl_instruction;
}

void Printer::remember_request(Kind kind, std::span<const uint8_t> b) {
    expected_head_ = expected_len_ = 0;
    read_id_ = -1;
    if (kind == Kind::dxl_instruction) {
        // The framer has validated the frame: view it without summing the checksum again.
        dxl::PacketView p;
        p.id = b[2];
        p.length = b[3];
        p.code = b[4];
        p.params = b.subspan(5, size_t(b[3]) - 2);
        p.checksum = b[b.size() - 1];
        p.bytes = b;
        expected_dc_ = false;
        if (p.code == uint8_t(dxl::Instruction::bulk_read)) {
            auto v = dxl::bulk_read_view(p);
            for (size_t i = 0; i < v.count && expected_len_ < expected_.size(); ++i)
                expected_[expected_len_++] = v.entry(i).id;
        } else if (dxl::expects_reply(p)) {
            expected_[expected_len_++] = p.id;
            if (p.code == uint8_t(dxl::Instruction::read)) {
                read_id_ = p.id;
                read_address_ = p.params[0];
                read_length_ = p.params[1];
            }
        }
    } else if (kind == Kind::dc_request) {
        expected_dc_ = true;
        if (b[2] != dc::kBroadcastId) expected_[expected_len_++] = b[2];
    } else if (kind == Kind::dc_arm) {
        expected_dc_ = true;
        const size_t n = b[2];
        for (size_t i = 0; i < n; ++i) expected_[expected_len_++] = b[3 + dc::kArmEntrySize * i];
    }
}

// A Protocol 2.0 packet: its instruction byte says which way it went (0x55 = status).
void Printer::dxl2_frame(const stream::Event& ev, const Origin& o, Buf& out) {
    const bool request = (ev.readings & stream::kDxl2Instruction) != 0;
    Direction d = o.direction;
    if (d == Direction::unknown) d = request ? Direction::to_device : Direction::from_device;
    prefix(o, d, out);
    ++packets_;
    ++kind_counts_[request ? kDxl2Instruction : kDxl2Status];
    if (request) dxl2_.instruction(ev.bytes, out);
    else dxl2_.status(ev.bytes, out);
    // A 2.0 arm model's joint targets, as a 1.0 model's (targets_of_packet).
    if (request && opt_.model && opt_.model->protocol == Protocol::dynamixel2) targets(ev.bytes, out);
    put(out, opt_.json ? ",\"checksum\":\"ok\"}\n" : " checksum=ok\n");
    expected_head_ = expected_len_ = 0;  // a 2.0 packet answers no 1.0 or DC request
}

void Printer::frame(const stream::Event& ev, const Origin& o, Buf& out) {
    if (ev.readings & (stream::kDxl2Instruction | stream::kDxl2Status)) return dxl2_frame(ev, o, out);
    const Kind kind = classify(ev, o.direction);
    const auto b = ev.bytes;
    const bool is_request = kind == Kind::dxl_instruction || kind == Kind::dc_request ||
                            kind == Kind::dc_arm;
    Direction d = o.direction;
    if (d == Direction::unknown) d = is_request ? Direction::to_device : Direction::from_device;
    if (!opt_.json && !opt_.model && opt_.fast && o.timestamp.size() < 256 && fast_text(ev, kind, o, d, out)) {
        ++packets_;
        count(kind, b);
        converse(kind, is_request, b);
        return;
    }
    prefix(o, d, out);
    ++packets_;
    count(kind, b);
    switch (kind) {
        case Kind::dxl_instruction: dxl_instruction_text(b, out); break;
        case Kind::dxl_status: dxl_status_text(b, out); break;
        case Kind::dc_request: dc_request_text(b, out); break;
        case Kind::dc_status: dc_status_text(b, out); break;
        case Kind::dc_arm: dc_arm_text(b, out); break;
    }
    put(out, opt_.json ? ",\"checksum\":\"ok\"}\n" : " checksum=ok\n");
    converse(kind, is_request, b);
}

// A READ's address, register name and length.
void Printer::dxl_read_text(const dxl::PacketView& p, Buf& out) const {
    const bool json = opt_.json;
    auto it = fmt::appender(out);
    const dxl::Register* r = dxl::register_at(p.params[0]);
    if (json) {
        fmt::format_to(it, ",\"address\":{},\"length\":{}", p.params[0], p.params[1]);
        if (r) fmt::format_to(it, ",\"register\":\"{}\"", r->name);
    } else {
        fmt::format_to(it, " address={}", p.params[0]);
        if (r) fmt::format_to(it, " ({})", r->name);
        fmt::format_to(it, " length={}", p.params[1]);
    }
}

// A SYNC_WRITE's address, data length and entries, each with its register fields.
void Printer::dxl_sync_write_text(const dxl::PacketView& p, Buf& out) const {
    const bool json = opt_.json;
    auto it = fmt::appender(out);
    auto v = dxl::sync_write_view(p);
    if (json)
        fmt::format_to(it, ",\"address\":{},\"data_length\":{},\"entries\":[",
                       v.address, v.data_length);
    else {
        put(out, " address=");
        put_u(out, v.address);
        put(out, " data_length=");
        put_u(out, v.data_length);
    }
    for (size_t i = 0; i < v.count; ++i) {
        if (json) {
            fmt::format_to(it, "{}{{\"id\":{}", i ? "," : "", v.id(i));
            device(v.id(i), false, out);
            dxl_fields(v.address, v.data(i), v.id(i), out);
            out.push_back('}');
        } else {
            put(out, " [id=");
            put_u(out, v.id(i));
            device(v.id(i), false, out);
            dxl_fields(v.address, v.data(i), v.id(i), out);
            out.push_back(']');
        }
    }
    if (json) out.push_back(']');
}

// A BULK_READ's entries; a servo that does not answer it (the RX-64 of 1.0 packets without
// --servo, or a --servo whose registry file has no bulk_read) is said so.
void Printer::dxl_bulk_read_text(const dxl::PacketView& p, Buf& out) const {
    const bool json = opt_.json;
    auto it = fmt::appender(out);
    auto v = dxl::bulk_read_view(p);
    const bool answered = opt_.servo && opt_.servo->protocol == 1 && opt_.servo->bulk_read;
    const std::string_view who = opt_.servo && opt_.servo->protocol == 1 ? std::string_view(opt_.servo->name) : "RX-64";
    if (json) fmt::format_to(it, ",{}\"entries\":[", answered ? "" : fmt::format("\"note\":\"the {} does not support BULK_READ\",", who));
    else if (!answered) fmt::format_to(it, " (the {} does not support BULK_READ)", who);
    for (size_t i = 0; i < v.count; ++i) {
        auto e = v.entry(i);
        if (json)
            fmt::format_to(it, "{}{{\"id\":{},\"address\":{},\"length\":{}}}",
                           i ? "," : "", e.id, e.address, e.length);
        else
            fmt::format_to(it, " [id={} address={} length={}]", e.id, e.address, e.length);
    }
    if (json) out.push_back(']');
}

// A Dynamixel instruction: its name, id, device and parameters, and the targets it sets.
void Printer::dxl_instruction_text(std::span<const uint8_t> b, Buf& out) {
    const bool json = opt_.json;
    auto it = fmt::appender(out);
    auto p = dxl::parse_frame(b).packet;
    const auto ins = static_cast<dxl::Instruction>(p.code);
    if (json)
        fmt::format_to(it, ",\"protocol\":\"dxl\",\"type\":\"instruction\",\"instruction\":\"{}\",\"id\":{}",
                       dxl::to_string(ins), p.id);
    else
    {
        put(out, "dxl ");
        put(out, dxl::to_string(ins));
        put(out, " id=");
        put_u(out, p.id);
    }
    device(p.id, false, out);
    switch (ins) {
        case dxl::Instruction::read: dxl_read_text(p, out); break;
        case dxl::Instruction::write:
        case dxl::Instruction::reg_write:
            if (json) fmt::format_to(it, ",\"address\":{}", p.params[0]);
            dxl_fields(p.params[0], p.params.subspan(1), p.id, out);
            break;
        case dxl::Instruction::sync_write: dxl_sync_write_text(p, out); break;
        case dxl::Instruction::bulk_read: dxl_bulk_read_text(p, out); break;
        default: break;
    }
    if (ins == dxl::Instruction::write || ins == dxl::Instruction::reg_write ||
        ins == dxl::Instruction::sync_write)
        targets(b, out);
}

// The start of a status of either protocol: id, device, the error byte and its bits by name.
void Printer::status_head(int id, uint8_t error, bool dc, Buf& out) const {
    if (opt_.json) {
        put(out, dc ? ",\"protocol\":\"dc\",\"type\":\"status\",\"id\":" : ",\"protocol\":\"dxl\",\"type\":\"status\",\"id\":");
        put_u(out, unsigned(id));
        device(id, dc, out);
        put(out, ",\"error\":");
        put_u(out, error);
        put(out, ",\"error_names\":\"");
        put_errors(out, error, dc);
        out.push_back('"');
        return;
    }
    put(out, dc ? "dc status id=" : "dxl status id=");
    put_u(out, unsigned(id));
    device(id, dc, out);
    put(out, " error=");
    put_errors(out, error, dc);
}

// A Dynamixel status: id, device, error bits and the parameters (register fields when it answers
// the last READ).
void Printer::dxl_status_text(std::span<const uint8_t> b, Buf& out) {
    const bool json = opt_.json;
    auto p = dxl::parse_frame(b).packet;
    status_head(p.id, p.code, false, out);
    if (!p.params.empty()) {
        if (read_id_ == p.id && read_length_ == p.params.size()) {
            dxl_fields(read_address_, p.params, p.id, out);
        } else if (json) {
            put(out, ",\"params\":\"");
            put_hex(out, p.params);
            out.push_back('"');
        } else {
            put(out, " params=");
            put_hex(out, p.params);
        }
    }
}

// A DC joint WRITE or READ.
void Printer::dc_request_text(std::span<const uint8_t> b, Buf& out) {
    const bool json = opt_.json;
    auto it = fmt::appender(out);
    auto d = dc::decode_joint_request(b).value;
    const bool w = d.instr == dc::Instr::write;
    if (json)
        fmt::format_to(it, ",\"protocol\":\"dc\",\"type\":\"request\",\"instruction\":\"{}\",\"id\":{}",
                       w ? "joint_write" : "joint_read", d.id);
    else
    {
        put(out, w ? "dc joint_write id=" : "dc joint_read id=");
        put_u(out, d.id);
    }
    device(d.id, true, out);
    if (w) {
        if (json) {
            fmt::format_to(it, ",\"en\":{},\"speed\":{},\"position\":{},\"position_deg\":",
                           d.enable, d.speed, d.position);
            put_tenths(out, dc_position_tenths(d.position));
        } else {
            put(out, " en=");
            put_u(out, d.enable);
            put(out, " speed=");
            put_u(out, d.speed);
            put_dc_position(out, d.position);
        }
        targets(b, out);
    }
}

// A DC joint status: error bits and the position of a READ reply.
void Printer::dc_status_text(std::span<const uint8_t> b, Buf& out) {
    const bool json = opt_.json;
    auto it = fmt::appender(out);
    auto s = dc::decode_status(b).value;
    status_head(s.id, s.error, true, out);
    if (!s.position) return;
    if (json)
        fmt::format_to(it, ",\"position\":{},\"position_deg\":{:.1f}", *s.position,
                       dc::position_to_deg(*s.position));
    else
        put_dc_position(out, *s.position);
}

// A DC arm packet: every entry, and the targets it sets.
void Printer::dc_arm_text(std::span<const uint8_t> b, Buf& out) {
    const bool json = opt_.json;
    auto it = fmt::appender(out);
    auto a = dc::decode_arm_packet(b).value;
    if (json)
        fmt::format_to(it, ",\"protocol\":\"dc\",\"type\":\"arm\",\"arm\":{},\"n\":{},\"joints\":[",
                       a.arm, a.count);
    else
    {
        put(out, "dc arm arm=");
        put_u(out, a.arm);
        put(out, " n=");
        put_u(out, a.count);
    }
    for (size_t i = 0; i < a.count; ++i) {
        const auto& c = a.joints[i];
        const bool w = c.instr == dc::Instr::write;
        if (json) {
            fmt::format_to(it, "{}{{\"id\":{},\"instruction\":\"{}\"", i ? "," : "", c.id,
                           w ? "write" : "read");
            device(c.id, true, out);
            if (w)
                fmt::format_to(it, ",\"en\":{},\"speed\":{},\"position\":{},\"position_deg\":{:.1f}",
                               c.enable, c.speed, c.position, dc::position_to_deg(c.position));
            out.push_back('}');
        } else {
            put(out, " [id=");
            put_u(out, c.id);
            device(c.id, true, out);
            if (w) {
                put(out, " write en=");
                put_u(out, c.enable);
                put(out, " speed=");
                put_u(out, c.speed);
                put_dc_position(out, c.position);
                put(out, "]");
            } else {
                put(out, " read]");
            }
        }
    }
    if (json) out.push_back(']');
    targets(b, out);
}

// The conversation: a reply consumes what was expected, a request sets it.
void Printer::converse(Kind kind, bool is_request, std::span<const uint8_t> b) {
    if (is_request) {
        remember_request(kind, b);
    } else if (expected_len_ > 0 && expected_[expected_head_] == b[2]) {
        ++expected_head_;
        --expected_len_;
        if (kind == Kind::dxl_status && expected_len_ == 0) read_id_ = -1;
    } else {
        expected_head_ = expected_len_ = 0;
    }
}

// The statistics of one packet: its kind and the error bits of a status.
void Printer::count(Kind kind, std::span<const uint8_t> b) {
    const auto count_bits = [](uint8_t err, std::array<uint64_t, 8>& bits) {
        for (int bit = 0; bit < 8; ++bit)
            if (err & (1u << bit)) ++bits[bit];
    };
    switch (kind) {
        case Kind::dxl_instruction: ++kind_counts_[dxl_kind_index(b[4])]; break;
        case Kind::dxl_status:
            ++kind_counts_[kDxlStatus];
            count_bits(b[4], dxl_error_bits_);
            break;
        case Kind::dc_request:
            ++kind_counts_[b[4] == uint8_t(dc::Instr::write) ? kDcWrite : kDcRead];
            break;
        case Kind::dc_status:
            ++kind_counts_[kDcStatus];
            count_bits(b[4], dc_error_bits_);
            break;
        case Kind::dc_arm: ++kind_counts_[kDcArm]; break;
    }
}

namespace {

// The instructions the fast path writes (the others take the general path).
bool raw_handles_instruction(uint8_t code) {
    return code == uint8_t(dxl::Instruction::sync_write) || code == uint8_t(dxl::Instruction::read);
}

void raw_prefix(Raw& w, const Origin& o, Direction d) {
    if (!o.timestamp.empty()) {
        w.s(o.timestamp);
        w.c(' ');
    }
    w.c('@');
    w.u(unsigned(o.offset));
    w.s(d == Direction::to_device ? " > " : d == Direction::from_device ? " < " : " ? ");
}

void raw_dxl_instruction(Raw& w, std::span<const uint8_t> b) {
    const auto params = b.subspan(5, b[3] - 2);
    if (b[4] == uint8_t(dxl::Instruction::sync_write)) {
        const uint8_t addr = params[0], l = params[1];
        w.s("dxl sync_write id=");
        w.u(b[2]);
        w.s(" address=");
        w.u(addr);
        w.s(" data_length=");
        w.u(l);
        for (size_t i = 2; i + l + 1 <= params.size(); i += l + 1u) {
            w.s(" [id=");
            w.u(params[i]);
            w.fields(addr, params.subspan(i + 1, l));
            w.c(']');
        }
        return;
    }
    w.s("dxl read id=");
    w.u(b[2]);
    w.s(" address=");
    w.u(params[0]);
    if (const dxl::Register* r = dxl::register_at(params[0])) {
        w.s(" (");
        w.s(r->name);
        w.c(')');
    }
    w.s(" length=");
    w.u(params[1]);
}

// `read_length`: the length of the READ this status answers, 0 when it answers none.
void raw_dxl_status(Raw& w, std::span<const uint8_t> b, uint8_t read_address, size_t read_length) {
    const auto params = b.subspan(5, b[3] - 2);
    w.s("dxl status id=");
    w.u(b[2]);
    w.s(" error=");
    w.errors(b[4], false);
    if (params.empty()) return;
    if (read_length == params.size()) {
        w.fields(read_address, params);
    } else {
        w.s(" params=");
        w.hex(params);
    }
}

// " en=E speed=S position=P (D deg)" of a joint WRITE or an arm packet's WRITE entry.
void raw_dc_write_fields(Raw& w, const uint8_t* en_speed_pos) {
    w.s(" en=");
    w.u(en_speed_pos[0]);
    w.s(" speed=");
    w.u(en_speed_pos[1]);
    w.dc_position(unsigned(en_speed_pos[2] | (en_speed_pos[3] << 8)));
}

void raw_dc_request(Raw& w, std::span<const uint8_t> b) {
    const bool wr = b[4] == uint8_t(dc::Instr::write);
    w.s(wr ? "dc joint_write id=" : "dc joint_read id=");
    w.u(b[2]);
    if (wr) raw_dc_write_fields(w, &b[5]);
}

void raw_dc_status(Raw& w, std::span<const uint8_t> b) {
    w.s("dc status id=");
    w.u(b[2]);
    w.s(" error=");
    w.errors(b[4], true);
    if (b[3] == dc::kStatusWithPositionLength) w.dc_position(unsigned(b[5] | (b[6] << 8)));
}

void raw_dc_arm(Raw& w, std::span<const uint8_t> b) {
    w.s("dc arm arm=");
    w.u(b[1]);
    w.s(" n=");
    w.u(b[2]);
    for (size_t i = 0; i < b[2]; ++i) {
        const uint8_t* e = &b[3 + dc::kArmEntrySize * i];
        w.s(" [id=");
        w.u(e[0]);
        if (e[1] == uint8_t(dc::Instr::write)) {
            w.s(" write");
            raw_dc_write_fields(w, e + 2);
            w.c(']');
        } else {
            w.s(" read]");
        }
    }
}

}  // namespace

// Text lines of the common packets without a model, written with plain stores (Raw): the same
// characters as the general path (tests/unit/capture_test.cpp compares the two). False for the
// packets it does not handle.
__attribute__((flatten)) bool Printer::fast_text(const stream::Event& ev, Kind kind, const Origin& o, Direction d,
                        Buf& out) {
    const auto b = ev.bytes;
    if (o.offset > 0xFFFFFFFFu) return false;
    if (kind == Kind::dxl_instruction && !raw_handles_instruction(b[4])) return false;
    // Longest line here: a 250-byte SYNC_WRITE of 1-byte entries, under 60 characters a byte.
    const size_t n0 = out.size();
    out.reserve(n0 + 16384 + o.timestamp.size());
    Raw w{out.data() + n0};
    raw_prefix(w, o, d);
    switch (kind) {
        case Kind::dxl_instruction: raw_dxl_instruction(w, b); break;
        case Kind::dxl_status:
            raw_dxl_status(w, b, read_address_, read_id_ == b[2] ? read_length_ : 0);
            break;
        case Kind::dc_request: raw_dc_request(w, b); break;
        case Kind::dc_status: raw_dc_status(w, b); break;
        case Kind::dc_arm: raw_dc_arm(w, b); break;
    }
    w.s(" checksum=ok\n");
    out.resize(size_t(w.p - out.data()));
    return true;
}

void Printer::junk(const stream::Event& ev, const Origin& o, Buf& out) {
    ++junk_spans_;
    junk_bytes_ += ev.size;
    auto it = fmt::appender(out);
    prefix(o, o.direction, out);
    const bool more = ev.size > ev.bytes.size();
    if (opt_.json) {
        fmt::format_to(it, ",\"type\":\"junk\",\"size\":{},\"bytes\":\"", ev.size);
        put_hex(out, ev.bytes);
        put(out, more ? " ...\"" : "\"");
        if (ev.reject != stream::Reject::none) {
            fmt::format_to(it, ",\"rejected\":{{\"offset\":{},\"reason\":\"{}\"",
                           o.offset + (ev.reject_offset - ev.offset), stream::to_string(ev.reject));
            if (ev.reject == stream::Reject::bad_checksum)
                fmt::format_to(it, ",\"checksum\":{},\"expected\":{}", ev.reject_checksum,
                               ev.reject_expected);
            out.push_back('}');
        }
        put(out, ",\"checksum\":\"none\"}\n");
        return;
    }
    fmt::format_to(it, "junk size={} bytes=", ev.size);
    put_hex(out, ev.bytes);
    if (more) put(out, " ...");
    if (ev.reject != stream::Reject::none) {
        fmt::format_to(it, " (packet at @{} rejected: {}", o.offset + (ev.reject_offset - ev.offset),
                       stream::to_string(ev.reject));
        if (ev.reject == stream::Reject::bad_checksum)
            fmt::format_to(it, ", checksum {:02X}, expected {:02X}", ev.reject_checksum,
                           ev.reject_expected);
        out.push_back(')');
    }
    out.push_back('\n');
    // Junk breaks "directly follows".
    expected_head_ = expected_len_ = 0;
}

void Printer::event(const stream::Event& ev, const Origin& origin, Buf& out) {
    // Room for the longest line (a SYNC_WRITE of 81 entries) so that appends do not reallocate.
    if (out.capacity() - out.size() < 8192) out.reserve(out.size() * 2 + 16384);
    if (ev.type == stream::Event::Type::junk)
        junk(ev, origin, out);
    else
        frame(ev, origin, out);
}

void Printer::stats(Buf& out, uint64_t bad_checksums, uint64_t bad_fields, uint64_t truncated) const {
    auto it = fmt::appender(out);
    if (opt_.json) {
        fmt::format_to(it, "{{\"stats\":{{\"packets\":{},\"kinds\":{{", packets_);
        bool first = true;
        for (size_t k = 0; k < kKindCount; ++k) {
            if (!kind_counts_[k]) continue;
            fmt::format_to(it, "{}\"{}\":{}", first ? "" : ",", kKindNames[k], kind_counts_[k]);
            first = false;
        }
        fmt::format_to(it,
                       "}},\"bad_checksums\":{},\"bad_fields\":{},\"truncated\":{},\"junk_spans\":{},"
                       "\"junk_bytes\":{},\"dxl_error_bits\":{{",
                       bad_checksums, bad_fields, truncated, junk_spans_, junk_bytes_);
        first = true;
        for (int b = 0; b < 7; ++b) {
            if (!dxl_error_bits_[b]) continue;
            fmt::format_to(it, "{}\"{}\":{}", first ? "" : ",", dxl::error_bit_name(b), dxl_error_bits_[b]);
            first = false;
        }
        put(out, "},\"dc_error_bits\":{");
        first = true;
        for (int b = 0; b < 7; ++b) {
            if (!dc_error_bits_[b]) continue;
            fmt::format_to(it, "{}\"{}\":{}", first ? "" : ",", dc::error_bit_name(b), dc_error_bits_[b]);
            first = false;
        }
        put(out, "}}}\n");
        return;
    }
    fmt::format_to(it, "# packets: {}\n", packets_);
    for (size_t k = 0; k < kKindCount; ++k)
        if (kind_counts_[k]) fmt::format_to(it, "#   {}: {}\n", kKindNames[k], kind_counts_[k]);
    fmt::format_to(it, "# bad checksums: {}\n# rejected fields: {}\n# truncated: {}\n", bad_checksums,
                   bad_fields, truncated);
    fmt::format_to(it, "# junk: {} bytes in {} spans\n", junk_bytes_, junk_spans_);
    for (int b = 0; b < 7; ++b)
        if (dxl_error_bits_[b])
            fmt::format_to(it, "# dxl error {}: {}\n", dxl::error_bit_name(b), dxl_error_bits_[b]);
    for (int b = 0; b < 7; ++b)
        if (dc_error_bits_[b])
            fmt::format_to(it, "# dc error {}: {}\n", dc::error_bit_name(b), dc_error_bits_[b]);
}

std::string describe_packet(std::span<const uint8_t> packet, Direction direction,
                            const Options& opt, stream::Protocols protocols) {
    stream::Framer f(protocols);
    Printer p(opt);
    Buf out;
    f.feed(packet);
    f.finish();
    stream::Event ev;
    while (f.next(ev)) p.event(ev, Origin{ev.offset, direction, {}}, out);
    std::string s(out.data(), out.size());
    // One line per event; a caller with one packet gets one line.
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
}

}  // namespace arm::text
