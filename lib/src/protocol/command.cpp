#include "arm/protocol/command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "arm/base/number_range.hpp"
#include "arm/base/units.hpp"
#include "arm/model/limits.hpp"
#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/records/record_ranges.hpp"
#include "arm/records/tokens.hpp"
#include "protocol/command_parse.hpp"
#include "protocol/command_servo.hpp"

namespace arm::motion {

std::string_view to_string(Kind k) {
    switch (k) {
        case Kind::move: return "move";
        case Kind::joint: return "joint";
        case Kind::gripper: return "gripper";
        case Kind::ping: return "ping";
        case Kind::read: return "read";
        case Kind::write: return "write";
        case Kind::reg_write: return "reg-write";
        case Kind::action: return "action";
        case Kind::reset: return "reset";
        case Kind::sync_write: return "sync-write";
        case Kind::torque: return "torque";
        case Kind::sync_read: return "sync-read";
        case Kind::fast_sync_read: return "fast-sync-read";
        case Kind::bulk_read: return "bulk-read";
        case Kind::fast_bulk_read: return "fast-bulk-read";
        case Kind::bulk_write: return "bulk-write";
        case Kind::reboot: return "reboot";
        case Kind::factory_reset: return "factory-reset";
        case Kind::clear: return "clear";
        case Kind::backup: return "backup";
    }
    return "?";
}

bool Targets::moves() const {
    for (const auto& v : q)
        if (v) return true;
    return gripper.has_value();
}

// ---- parsing ------------------------------------------------------------------------------

namespace {

// A number token of a motion record. Longer than 64 characters is no angle anyone writes.
bool parse_double(std::string_view t, double& v) {
    return t.size() <= 64 && records::parse_number(t, v);
}

using detail::parse_id;
using detail::parse_long;
using detail::Parse;
using detail::Result;

// One trailing key=value option (speed=, arm=, t=) into the command.
Result parse_option(std::string_view t, std::string_view key, std::string_view val, bool rad,
                    double to_rad, Command& out) {
    if (key == "speed") {
        double v;
        if (out.speed || !parse_double(val, v) || v < 0)
            return fmt::format("'{}' is not a speed (expected speed={} >= 0, once)", t,
                               rad ? "RAD_PER_S" : "DEG_PER_S");
        if (auto e = range_error("speed", v, rad ? records::kSpeedRadS : records::kSpeedDegS)) return e;
        out.speed = v * to_rad;
    } else if (key == "arm") {
        if (out.arm != Side::unspecified || (val != "right" && val != "left"))
            return fmt::format("'{}' is not an arm (expected arm=right or arm=left, once)", t);
        out.arm = val == "right" ? Side::right : Side::left;
    } else if (key == "t") {
        double v;
        if (out.t_ms || !parse_double(val, v))
            return fmt::format("'{}' is not a timestamp (expected t=MS, once)", t);
        if (auto e = range_error("t", v, records::kTimeMs)) return e;
        out.t_ms = v;
    } else {
        return fmt::format("unknown option {} (expected speed=, arm= or t=)", printable_quote(t));
    }
    return std::nullopt;
}

// Takes the trailing key=value options off `n` tokens; sync-write's ID=VALUE pairs have
// numeric keys and stay.
Result parse_trailing_options(std::span<const std::string_view> tok, size_t& n, bool rad,
                              double to_rad, Command& out) {
    while (n > 1) {
        const std::string_view t = tok[n - 1];
        std::string_view key, val;
        if (!records::split_key_value(t, key, val) || (key[0] >= '0' && key[0] <= '9')) break;
        if (auto e = parse_option(t, key, val, rad, to_rad, out)) return e;
        --n;
    }
    return std::nullopt;
}

// "5 joint angles q1 q2 q3 q4 q5", "1 joint angle q1": what a move of n joints carries.
std::string angles_text(int n) {
    std::string s = fmt::format("{} joint angle{}", n, n == 1 ? "" : "s");
    for (int i = 1; i <= n; ++i) s += fmt::format(" q{}", i);
    return s;
}

Result parse_move(const Parse& p) {
    const size_t off = p.a[0] == "move" ? 1 : 0;  // a bare record of n angles is a move too
    const int n = p.shape.joints;
    if (p.a.size() - off != size_t(n))
        return fmt::format("expected {}, got {}", angles_text(n), p.a.size() - off);
    p.out.kind = Kind::move;
    p.out.q.n = n;
    for (int i = 0; i < n; ++i) {
        double v;
        if (!parse_double(p.a[off + i], v))
            return fmt::format("'{}' is not a number (expected {})", p.a[off + i], angles_text(n));
        if (auto e = range_error(fmt::format("q{}", i + 1), v, records::angle_range(p.rad))) return e;
        p.out.q[size_t(i)] = v * p.to_rad;
    }
    return std::nullopt;
}

Result parse_joint(const Parse& p) {
    if (p.a.size() != 3) return p.count_error("J DEG");
    long j;
    if (!parse_long(p.a[1], j) || j < 1 || j > p.shape.joints)
        return fmt::format("'{}' is not a joint (expected 1..{})", p.a[1], p.shape.joints);
    double v;
    if (!parse_double(p.a[2], v)) return fmt::format("'{}' is not an angle", p.a[2]);
    if (auto e = range_error("angle", v, records::angle_range(p.rad))) return e;
    p.out.kind = Kind::joint;
    p.out.joint = int(j);
    p.out.angle = v * p.to_rad;
    return std::nullopt;
}

Result parse_gripper(const Parse& p) {
    if (!p.shape.gripper) return "the model has no gripper (its file has no [gripper])";
    if (p.a.size() != 2) return p.count_error("open, close or an angle");
    p.out.kind = Kind::gripper;
    if (p.a[1] == "open") {
        p.out.gripper = GripperTarget::open;
    } else if (p.a[1] == "close") {
        p.out.gripper = GripperTarget::close;
    } else {
        double v;
        if (!parse_double(p.a[1], v)) return fmt::format("'{}' is not open, close or an angle", p.a[1]);
        if (auto e = range_error("gripper angle", v, records::angle_range(p.rad))) return e;
        p.out.gripper = GripperTarget::angle;
        p.out.angle = v * p.to_rad;
    }
    return std::nullopt;
}

Result parse_reset(const Parse& p) {
    if (p.a.size() != 2) return p.count_error("ID");
    p.out.kind = Kind::reset;
    return parse_id(p.a[1], p.out.id, true);
}

Result parse_action(const Parse& p) {
    if (p.a.size() != 1) return p.count_error("no arguments");
    p.out.kind = Kind::action;
    p.out.id = dxl::kBroadcastId;
    return std::nullopt;
}

Result parse_read(const Parse& p) {
    if (p.a.size() < 2 || p.a.size() > 4) return p.count_error("ID REG [LEN]");
    p.out.kind = Kind::read;
    if (auto e = parse_id(p.a[1], p.out.id, false)) return e;
    if (p.a.size() >= 3) p.out.reg = std::string(p.a[2]);
    if (p.a.size() == 4) {
        long l;
        if (!parse_long(p.a[3], l) || l < 1 || l > 255)
            return fmt::format("'{}' is not a length (expected 1..255 bytes)", p.a[3]);
        p.out.length = int(l);
    }
    return std::nullopt;
}

Result parse_write(const Parse& p) {
    if (p.a.size() != 4) return p.count_error("ID REG VALUE");
    p.out.kind = p.a[0] == "write" ? Kind::write : Kind::reg_write;
    if (auto e = parse_id(p.a[1], p.out.id, true)) return e;
    p.out.reg = std::string(p.a[2]);
    if (!parse_long(p.a[3], p.out.value)) return fmt::format("'{}' is not an integer value", p.a[3]);
    return std::nullopt;
}

Result parse_sync_write(const Parse& p) {
    if (p.a.size() < 3) return p.count_error("REG ID=VALUE ...");
    p.out.kind = Kind::sync_write;
    p.out.reg = std::string(p.a[1]);
    for (size_t i = 2; i < p.a.size(); ++i) {
        auto eq = p.a[i].find('=');
        int id;
        long v;
        if (eq == std::string_view::npos || parse_id(p.a[i].substr(0, eq), id, false) ||
            !parse_long(p.a[i].substr(eq + 1), v))
            return fmt::format("'{}' is not ID=VALUE (ID 0..253, VALUE an integer)", p.a[i]);
        p.out.sync.emplace_back(id, v);
    }
    return std::nullopt;
}

Result parse_torque(const Parse& p) {
    if (p.a.size() != 3) return p.count_error("ID|all on|off");
    p.out.kind = Kind::torque;
    if (p.a[1] == "all") {
        p.out.all = true;
        p.out.id = dxl::kBroadcastId;
    } else if (auto e = parse_id(p.a[1], p.out.id, true)) {
        return e;
    }
    if (p.a[2] != "on" && p.a[2] != "off") return fmt::format("'{}' is not on or off", p.a[2]);
    p.out.on = p.a[2] == "on";
    return std::nullopt;
}

// The command words. Motion commands take speed= and arm=; the others do not.
struct Verb {
    std::string_view word;
    bool motion;
    Result (*parse)(const Parse&);
};
constexpr Verb kVerbs[] = {
    {"move", true, parse_move},           {"joint", true, parse_joint},
    {"gripper", true, parse_gripper},     {"ping", false, detail::parse_ping},
    {"reset", false, parse_reset},        {"action", false, parse_action},
    {"read", false, parse_read},          {"write", false, parse_write},
    {"reg-write", false, parse_write},    {"sync-write", false, parse_sync_write},
    {"torque", false, parse_torque},
    {"sync-read", false, detail::parse_sync_read},
    {"fast-sync-read", false, detail::parse_sync_read},
    {"bulk-read", false, detail::parse_bulk_read},
    {"fast-bulk-read", false, detail::parse_bulk_read},
    {"bulk-write", false, detail::parse_bulk_write},
    {"reboot", false, detail::parse_one_id},
    {"clear", false, detail::parse_one_id},
    {"factory-reset", false, detail::parse_factory_reset},
    {"backup", false, detail::parse_backup},
};

const Verb* find_verb(std::string_view word) {
    double number;
    if (parse_double(word, number)) return &kVerbs[0];  // 5 bare angles: a move
    for (const Verb& v : kVerbs)
        if (v.word == word) return &v;
    return nullptr;
}

}  // namespace

std::optional<std::string> parse_command(std::string_view record, bool rad, Command& out,
                                         const RecordShape& shape) {
    static thread_local std::vector<std::string_view> tok;
    records::split_tokens(record, tok);
    out = Command{};
    if (tok.empty()) return "empty record (expected a motion command)";
    const double to_rad = rad ? 1.0 : kPi / 180.0;
    size_t n = tok.size();
    if (auto e = parse_trailing_options(tok, n, rad, to_rad, out)) return e;
    const Parse p{std::span<const std::string_view>(tok.data(), n), rad, to_rad, out, shape};
    const std::string_view w = p.a[0];
    const Verb* verb = find_verb(w);
    if ((!verb || !verb->motion) && (out.speed || out.arm != Side::unspecified))
        return fmt::format("speed= and arm= apply to motion records, not to {}", printable_quote(w));
    if (!verb)
        return fmt::format(
            "{} is not a motion command (expected {} joint angle{}, move, joint, gripper, ping, "
            "read, write, reg-write, action, reset, sync-write, torque, sync-read, "
            "fast-sync-read, bulk-read, fast-bulk-read, bulk-write, reboot, factory-reset, clear "
            "or backup)",
            printable_quote(w), shape.joints, shape.joints == 1 ? "" : "s");
    return verb->parse(p);
}

std::string to_record(const Command& c, bool rad) {
    const double k = rad ? 1.0 : 180.0 / kPi;
    std::string s;
    auto num = [&](double v) { s += fmt::format(" {:.17g}", v); };
    switch (c.kind) {
        case Kind::move:
            s = "move";
            for (double v : c.q) num(v * k);
            break;
        case Kind::joint:
            s = fmt::format("joint {}", c.joint);
            num(c.angle * k);
            break;
        case Kind::gripper:
            s = "gripper";
            if (c.gripper == GripperTarget::open) s += " open";
            else if (c.gripper == GripperTarget::close) s += " close";
            else num(c.angle * k);
            break;
        case Kind::ping: s = c.all ? "ping all" : fmt::format("ping {}", c.id); break;
        case Kind::reset: s = fmt::format("reset {}", c.id); break;
        case Kind::action: s = "action"; break;
        case Kind::read:
            s = fmt::format("read {}", c.id);
            if (!c.reg.empty()) s += " " + c.reg;
            if (c.length) s += fmt::format(" {}", c.length);
            break;
        case Kind::write:
        case Kind::reg_write:
            s = fmt::format("{} {} {} {}", to_string(c.kind), c.id, c.reg, c.value);
            break;
        case Kind::sync_write:
            s = "sync-write " + c.reg;
            for (auto [id, v] : c.sync) s += fmt::format(" {}={}", id, v);
            break;
        case Kind::torque:
            s = c.all ? "torque all" : fmt::format("torque {}", c.id);
            s += c.on ? " on" : " off";
            break;
        default: s = detail::multi_record(c); break;
    }
    if (c.speed) s += fmt::format(" speed={:.17g}", *c.speed * k);
    if (c.arm != Side::unspecified) s += c.arm == Side::right ? " arm=right" : " arm=left";
    if (c.t_ms) s += fmt::format(" t={:.17g}", *c.t_ms);
    return s;
}

// ---- encoding -----------------------------------------------------------------------------

const Model& model_for_side(const Model& model, Side side) {
    if (side == Side::unspecified || model.protocol != Protocol::dc) return model;
    const int arm = side == Side::right ? 1 : 2;
    if (model.arm_id == arm) return model;
    static const Model right = *builtin_model("dc-arm");
    static const Model left = *builtin_model("dc-arm-left");
    return arm == 1 ? right : left;
}

namespace detail {

constexpr double kLimitTolerance = 1e-9;  // [rad]: angles printed and read back may differ by ulps

std::string deg_str(double rad) { return fmt::format("{:.3f} deg", rad_to_deg(rad)); }

// "joint 3" or "gripper" (index kGripperIndex): built only for error messages, off the hot path.
std::string what_name(int index) {
    return index < kGripperIndex ? fmt::format("joint {}", index + 1) : std::string("gripper");
}

std::optional<std::string> check_joint(const Joint& j, int index, double q) {
    if (q < j.min - kLimitTolerance || q > j.max + kLimitTolerance)
        return fmt::format("joint {} ({}) = {} is outside its limits {:.1f}..{:.1f} deg", index + 1,
                           j.name, deg_str(q), rad_to_deg(j.min), rad_to_deg(j.max));
    return std::nullopt;
}

std::optional<std::string> check_gripper(const Gripper& g, double a) {
    if (a < g.min - kLimitTolerance || a > g.max + kLimitTolerance)
        return fmt::format("gripper = {} is outside its limits {:.1f}..{:.1f} deg", deg_str(a),
                           rad_to_deg(g.min), rad_to_deg(g.max));
    return std::nullopt;
}

// Raw position of one device, rounded to the nearest unit and checked against the device range.
std::optional<std::string> raw_position(const Actuator& act, const BusDevice& dev, double q,
                                        int what, int& raw) {
    const double r = std::round(angle_to_raw(act, dev, q));
    if (r < act.raw_min || r > act.raw_max)
        return fmt::format("{} = {} needs raw position {} on device {}, outside {}..{}", what_name(what),
                           deg_str(q), r, dev.id, act.raw_min, act.raw_max);
    raw = int(r);
    return std::nullopt;
}

}  // namespace detail

namespace {

using detail::check_gripper;
using detail::check_joint;
using detail::raw_position;
using detail::what_name;

// Raw speed for a joint speed [rad/s]. Speed 0 is refused for both protocols: a DC controller
// reads SPEED 0 as hold (the joint stays where it is, so a move at speed 0 never reaches its
// goal and arm-send --sequential would wait for it in vain), the RX-64 reads moving_speed 0 as
// "full speed, no control".
std::optional<std::string> raw_speed(const Actuator& act, double max_speed, double speed,
                                     int what, bool dc, int& raw) {
    if (speed > max_speed * (1 + 1e-9))
        return fmt::format("speed {:.3f} deg/s for {} is above its limit {:.3f} deg/s",
                           rad_to_deg(speed), what_name(what), rad_to_deg(max_speed));
    double r = std::round(rad_to_deg(speed) * act.speed_units_per_deg_s);
    if (speed > 0 && r < 1) r = 1;  // slowest non-zero speed rather than a surprise
    if (r == 0)
        return dc ? "speed=0 cannot move a DC joint (SPEED 0 means hold: the joint would stay where "
                    "it is and never reach its goal); give a speed above 0"
                  : "speed=0 cannot be sent to an RX-64 (moving_speed 0 means full speed); give a "
                    "speed above 0";
    if (r > act.speed_raw_max)
        return fmt::format("speed {:.3f} deg/s for {} needs raw speed {}, above {}",
                           rad_to_deg(speed), what_name(what), r, act.speed_raw_max);
    raw = int(r);
    return std::nullopt;
}

struct Target {
    const Actuator* act;
    double q;
    double max_speed;
    int what;  // joint index, kGripperIndex = gripper
};

std::optional<std::string> encode_dxl_motion(const Model& m, const Command& c, Bytes& out,
                                             std::vector<size_t>* ends) {
    static thread_local std::vector<Target> targets;
    static thread_local Bytes flat;
    targets.clear();
    flat.clear();
    if (c.kind == Kind::move) {
        for (int i = 0; i < joint_count(m); ++i) {
            if (auto e = check_joint(m.joints[i], i, c.q[i])) return e;
            targets.push_back({&m.joints[i].actuator, c.q[i], m.joints[i].max_speed, i});
        }
    } else if (c.kind == Kind::joint) {
        const int i = c.joint - 1;
        if (auto e = check_joint(m.joints[i], i, c.angle)) return e;
        targets.push_back({&m.joints[i].actuator, c.angle, m.joints[i].max_speed, i});
    } else {
        double a = c.gripper == GripperTarget::open    ? m.gripper.open
                   : c.gripper == GripperTarget::close ? m.gripper.close
                                                       : c.angle;
        if (auto e = check_gripper(m.gripper, a)) return e;
        targets.push_back({&m.gripper.actuator, a, m.gripper.max_speed, kGripperIndex});
    }
    static const dxl::Register& goal = *dxl::register_at(dxl::addr::goal_position);
    static const dxl::Register& speed_reg = *dxl::register_at(dxl::addr::moving_speed);
    const uint8_t data_len = c.speed ? 4 : 2;
    for (const auto& t : targets) {
        int speed_raw = 0;
        if (c.speed)
            if (auto e = raw_speed(*t.act, t.max_speed, *c.speed, t.what, false, speed_raw)) return e;
        for (const auto& dev : t.act->devices) {
            int raw = 0;
            if (auto e = raw_position(*t.act, dev, t.q, t.what, raw)) return e;
            if (auto e = dxl::check_write_value(goal, raw)) return e;
            if (c.speed)
                if (auto e = dxl::check_write_value(speed_reg, speed_raw)) return e;
            flat.push_back(uint8_t(dev.id));
            flat.push_back(uint8_t(raw & 0xFF));
            flat.push_back(uint8_t(raw >> 8));
            if (c.speed) {
                flat.push_back(uint8_t(speed_raw & 0xFF));
                flat.push_back(uint8_t(speed_raw >> 8));
            }
        }
    }
    if (c.kind == Kind::gripper) {
        // One servo: a plain WRITE (answered with a status the sender can check) of
        // goal_position [moving_speed] starting at address 30.
        Bytes params{uint8_t(goal.address)};
        params.insert(params.end(), flat.begin() + 1, flat.end());
        dxl::append_packet(out, flat[0], uint8_t(dxl::Instruction::write), params);
    } else {
        dxl::append_sync_write(out, goal.address, data_len, flat);
    }
    if (ends) ends->push_back(out.size());
    return std::nullopt;
}

std::optional<std::string> encode_dxl_raw(const Command& c, Bytes& out, std::vector<size_t>* ends) {
    const dxl::Register* reg = nullptr;
    if (c.kind == Kind::read || c.kind == Kind::write || c.kind == Kind::reg_write ||
        c.kind == Kind::sync_write) {
        if (c.reg.empty()) return fmt::format("'{}' needs a register", to_string(c.kind));
        reg = dxl::resolve_register(c.reg);
        if (!reg)
            return fmt::format("'{}' is not an RX-64 register (a control-table name such as "
                               "goal_position, or the address where one starts)",
                               c.reg);
    }
    auto value_bytes = [&](long v) {
        Bytes b{uint8_t(v & 0xFF)};
        if (reg->size == 2) b.push_back(uint8_t((v >> 8) & 0xFF));
        return b;
    };
    Bytes p;
    switch (c.kind) {
        case Kind::ping: p = dxl::ping(uint8_t(c.id)); break;
        case Kind::reset:
        case Kind::factory_reset: p = dxl::reset(uint8_t(c.id)); break;
        case Kind::action: p = dxl::action(); break;
        case Kind::read: {
            const int len = c.length ? c.length : reg->size;
            if (reg->address + len > int(dxl::kRx64TableSize))
                return fmt::format("read of {} bytes from {} runs past the end of the table (50)",
                                   len, reg->name);
            p = dxl::read(uint8_t(c.id), reg->address, uint8_t(len));
            break;
        }
        case Kind::write:
        case Kind::reg_write: {
            if (auto e = dxl::check_write_value(*reg, c.value)) return e;
            const Bytes d = value_bytes(c.value);
            p = c.kind == Kind::write ? dxl::write(uint8_t(c.id), reg->address, d)
                                      : dxl::reg_write(uint8_t(c.id), reg->address, d);
            break;
        }
        case Kind::sync_write: {
            std::vector<dxl::SyncWriteEntry> e;
            for (auto [id, v] : c.sync) {
                if (auto err = dxl::check_write_value(*reg, v))
                    return fmt::format("id {}: {}", id, *err);
                e.push_back({uint8_t(id), value_bytes(v)});
            }
            if (2 + e.size() * (1 + reg->size) > dxl::kMaxParams)
                return "sync-write has too many entries for one packet (250 bytes)";
            p = dxl::sync_write(reg->address, reg->size, e);
            break;
        }
        case Kind::torque: {
            const uint8_t v[] = {uint8_t(c.on ? 1 : 0)};
            p = dxl::write(uint8_t(c.id), dxl::addr::torque_enable, v);
            break;
        }
        default:
            return fmt::format("'{}' is not an RX-64 instruction (BULK_READ is the MX series')",
                               to_string(c.kind));
    }
    out.insert(out.end(), p.begin(), p.end());
    if (ends) ends->push_back(out.size());
    return std::nullopt;
}

std::optional<std::string> dc_joint_fields(const Actuator& act, double q, double max_speed,
                                           std::optional<double> speed, int what, int& pos,
                                           int& spd) {
    if (auto e = raw_position(act, act.devices[0], q, what, pos)) return e;
    if (pos > dc::kPositionMax) return fmt::format("{}: position {} above 720", what_name(what), pos);
    spd = kDcDefaultSpeed;
    if (speed)
        if (auto e = raw_speed(act, max_speed, *speed, what, true, spd)) return e;
    if (spd > dc::kSpeedMax) return fmt::format("{}: speed {} above 127", what_name(what), spd);
    return std::nullopt;
}

// A move: one arm packet with a WRITE entry per joint (at most dc::kMaxJoints).
std::optional<std::string> dc_move_packet(const Model& m, const Command& c, Bytes& p) {
    if (joint_count(m) > dc::kMaxJoints)
        return fmt::format("a DC arm packet carries at most {} joints; model {} has {} (move them "
                           "with 'joint J DEG')",
                           dc::kMaxJoints, m.name, joint_count(m));
    dc::ArmPacket a;
    a.arm = uint8_t(m.arm_id);
    for (int i = 0; i < joint_count(m); ++i) {
        const Joint& j = m.joints[i];
        if (auto e = check_joint(j, i, c.q[i])) return e;
        int pos, spd;
        if (auto e = dc_joint_fields(j.actuator, c.q[i], j.max_speed, c.speed, i, pos, spd)) return e;
        a.joints[a.count++] = {uint8_t(j.actuator.devices[0].id), dc::Instr::write, 1, uint8_t(spd), uint16_t(pos)};
    }
    p = dc::arm_packet(a);
    return std::nullopt;
}

std::optional<std::string> encode_dc(const Model& given, const Command& c, Bytes& out,
                                     std::vector<size_t>* ends) {
    const Model& m = model_for_side(given, c.arm);
    Bytes p;
    switch (c.kind) {
        case Kind::move:
            if (auto e = dc_move_packet(m, c, p)) return e;
            break;
        case Kind::joint:
        case Kind::gripper: {
            const bool g = c.kind == Kind::gripper;
            const Actuator& act = g ? m.gripper.actuator : m.joints[c.joint - 1].actuator;
            double q = c.angle;
            if (g) {
                q = c.gripper == GripperTarget::open    ? m.gripper.open
                    : c.gripper == GripperTarget::close ? m.gripper.close
                                                        : c.angle;
                if (auto e = check_gripper(m.gripper, q)) return e;
            } else if (auto e = check_joint(m.joints[c.joint - 1], c.joint - 1, q)) {
                return e;
            }
            int pos, spd;
            const double max_speed = g ? m.gripper.max_speed : m.joints[c.joint - 1].max_speed;
            if (auto e = dc_joint_fields(act, q, max_speed, c.speed, g ? kGripperIndex : c.joint - 1,
                                         pos, spd))
                return e;
            p = dc::joint_write(uint8_t(act.devices[0].id), 1, uint8_t(spd), uint16_t(pos));
            break;
        }
        case Kind::ping:
        case Kind::read: {
            if (c.id < dc::kMinId || c.id > dc::kMaxId)
                return fmt::format("id {} is not a DC joint controller (expected 1..12)", c.id);
            if (c.kind == Kind::read && !c.reg.empty() && c.reg != "present_position" &&
                c.reg != "position")
                return fmt::format("a DC joint READ returns the present position only; '{}' is not "
                                   "present_position",
                                   c.reg);
            if (c.length) return "a DC joint READ takes no length";
            p = dc::joint_read(uint8_t(c.id));
            break;
        }
        case Kind::write: {
            if (c.reg != "goal_position" && c.reg != "position")
                return fmt::format("the DC protocol writes goal_position only, not '{}'", c.reg);
            if ((c.id < dc::kMinId || c.id > dc::kMaxId) && c.id != dc::kBroadcastId)
                return fmt::format("id {} is not a DC joint controller (expected 1..12 or 254)", c.id);
            if (c.value < 0 || c.value > dc::kPositionMax)
                return fmt::format("goal_position = {} is outside 0..720", c.value);
            p = dc::joint_write(uint8_t(c.id), 1, kDcDefaultSpeed, uint16_t(c.value));
            break;
        }
        case Kind::torque: {
            if ((c.id < dc::kMinId || c.id > dc::kMaxId) && c.id != dc::kBroadcastId)
                return fmt::format("id {} is not a DC joint controller (expected 1..12 or all)", c.id);
            // SPEED 0 = hold: enabling or disabling never moves the joint.
            p = dc::joint_write(uint8_t(c.id), c.on ? 1 : 0, 0, dc::kPositionZero);
            break;
        }
        default:
            return fmt::format("'{}' is not part of the DC protocol (it has joint WRITE and READ and "
                               "the arm packet only)",
                               to_string(c.kind));
    }
    out.insert(out.end(), p.begin(), p.end());
    if (ends) ends->push_back(out.size());
    return std::nullopt;
}

// A motion command built for another shape of arm (records are parsed for one: RecordShape).
std::optional<std::string> shape_problem(const Model& m, const Command& c) {
    if (c.kind == Kind::move && c.q.size() != joint_count(m))
        return fmt::format("expected {}, got {}", angles_text(joint_count(m)), c.q.size());
    if (c.kind == Kind::joint && (c.joint < 1 || c.joint > joint_count(m)))
        return fmt::format("'{}' is not a joint (expected 1..{})", c.joint, joint_count(m));
    if (c.kind == Kind::gripper && !m.has_gripper) return fmt::format("model {} has no gripper", m.name);
    return std::nullopt;
}

}  // namespace

std::optional<std::string> encode(const Model& model, const Command& c, Bytes& out,
                                  std::vector<size_t>* packet_ends) {
    if (std::string why = bus_motion_problem(model); !why.empty()) return why;
    if (auto e = shape_problem(model, c)) return e;
    const size_t before = out.size();
    const size_t ends_before = packet_ends ? packet_ends->size() : 0;
    std::optional<std::string> e;
    if (model.protocol == Protocol::dynamixel1) {
        if (c.arm != Side::unspecified)
            e = fmt::format("arm= applies to the two-armed DC-Robot Arm; model {} has one arm",
                            model.name);
        else if (c.kind == Kind::move || c.kind == Kind::joint || c.kind == Kind::gripper)
            e = encode_dxl_motion(model, c, out, packet_ends);
        else if (!(e = detail::in_protocol1(c)))
            e = encode_dxl_raw(c, out, packet_ends);
    } else if (model.protocol == Protocol::dynamixel2) {
        if (c.arm != Side::unspecified)
            e = fmt::format("arm= applies to the two-armed DC-Robot Arm; model {} has one arm",
                            model.name);
        else
            e = detail::encode_dxl2_arm(model, c, out, packet_ends);
    } else {
        e = encode_dc(model, c, out, packet_ends);
    }
    // Raw writes bypass the joint mapping: check their effect on the arm. docs/cli.md: a command
    // that would move a joint outside the model's limits is a bad record; a tandem pair must not
    // be driven apart.
    if (!e && (c.kind == Kind::write || c.kind == Kind::reg_write || c.kind == Kind::sync_write ||
               c.kind == Kind::bulk_write)) {
        auto t = targets_of_packet(model_for_side(model, c.arm),
                                   std::span<const uint8_t>(out).subspan(before));
        const Model& m = model_for_side(model, c.arm);
        if (!t.ok()) e = t.error;
        for (int i = 0; i < joint_count(m) && !e; ++i)
            if (t.targets.q[i]) e = check_joint(m.joints[i], i, *t.targets.q[i]);
        if (!e && t.targets.gripper) e = check_gripper(m.gripper, *t.targets.gripper);
    }
    if (e) {
        out.resize(before);
        if (packet_ends) packet_ends->resize(ends_before);
    }
    return e;
}

std::optional<std::string> encode_raw(Protocol protocol, const registry::ServoModel* servo,
                                      const Command& c, Bytes& out,
                                      std::vector<size_t>* packet_ends) {
    if (c.kind == Kind::move || c.kind == Kind::joint || c.kind == Kind::gripper)
        return fmt::format("'{}' moves an arm's joints; name the arm with --model (without one, "
                           "raw commands only)",
                           to_string(c.kind));
    if (protocol == Protocol::dc) {
        // The DC raw commands (joint READ and WRITE by controller id) do not depend on the arm.
        static const Model dc_arm = *builtin_model("dc-arm");
        return encode_dc(dc_arm, c, out, packet_ends);
    }
    if (!servo)
        return fmt::format("Protocol {} registers are named from a servo model: give --servo MODEL",
                           protocol == Protocol::dynamixel1 ? "1.0" : "2.0");
    Bytes p;
    auto e = protocol == Protocol::dynamixel1 ? detail::encode_dxl1(*servo, c, p)
                                              : detail::encode_dxl2(*servo, c, p);
    if (e) return e;
    out.insert(out.end(), p.begin(), p.end());
    if (packet_ends) packet_ends->push_back(out.size());
    return std::nullopt;
}

// ---- targets of a packet -----------------------------------------------------------------

namespace {

struct DeviceRef {
    const Actuator* act = nullptr;
    const BusDevice* dev = nullptr;
    int joint = 0;  // 0..n-1, kGripperIndex = gripper
};

std::optional<DeviceRef> find_device(const Model& m, int id) {
    for (int i = 0; i < joint_count(m); ++i)
        for (const auto& d : m.joints[i].actuator.devices)
            if (d.id == id) return DeviceRef{&m.joints[i].actuator, &d, i};
    for (const auto& d : m.gripper.actuator.devices)
        if (d.id == id) return DeviceRef{&m.gripper.actuator, &d, kGripperIndex};
    return std::nullopt;
}

class Collector {
public:
    explicit Collector(const Model& m) : m_(m) {}

    void position(const DeviceRef& r, double raw) {
        const double q = raw_to_angle(*r.act, *r.dev, raw);
        auto& slot = r.joint < kGripperIndex ? res.targets.q[r.joint] : res.targets.gripper;
        if (slot) {
            // Tandem pair: both servos must agree to within one raw unit.
            const double unit = deg_to_rad(1.0 / r.act->units_per_degree);
            if (std::abs(*slot - q) > unit * 1.0000001 && res.error.empty())
                res.error = fmt::format("tandem servos of {} disagree: {:.3f} vs {:.3f} deg",
                                        what_name(r.joint), rad_to_deg(*slot), rad_to_deg(q));
            return;
        }
        slot = q;
    }
    void speed(const DeviceRef& r, double v) {
        (r.joint < kGripperIndex ? res.targets.speed[r.joint] : res.targets.gripper_speed) = v;
    }
    void enable(const DeviceRef& r, bool on) { res.targets.enable[r.joint] = on; }
    void unknown(int id) { res.targets.unknown_ids.push_back(id); }

    // A Dynamixel write of `data` at `address` to device `id` (a broadcast writes all devices).
    void dxl_write(int id, uint8_t address, std::span<const uint8_t> data) {
        if (id == dxl::kBroadcastId) {
            for (int i = 0; i < joint_count(m_); ++i)
                for (const auto& d : m_.joints[i].actuator.devices) dxl_write(d.id, address, data);
            for (const auto& d : m_.gripper.actuator.devices) dxl_write(d.id, address, data);
            return;
        }
        auto r = find_device(m_, id);
        auto byte = [&](unsigned a) -> int {
            return a >= address && a < address + data.size() ? data[a - address] : -1;
        };
        auto word = [&](unsigned a) -> int {
            int lo = byte(a), hi = byte(a + 1);
            return lo < 0 || hi < 0 ? -1 : lo | (hi << 8);
        };
        const int goal = word(dxl::addr::goal_position), spd = word(dxl::addr::moving_speed),
                  torque = byte(dxl::addr::torque_enable);
        if (goal < 0 && spd < 0 && torque < 0) return;
        if (!r) {
            unknown(id);
            return;
        }
        const Joint* j = r->joint < kGripperIndex ? &m_.joints[r->joint] : nullptr;
        if (goal >= 0) position(*r, goal);
        if (spd >= 0)
            speed(*r, spd == 0 ? (j ? j->max_speed : m_.gripper.max_speed)
                               : deg_to_rad(spd / r->act->speed_units_per_deg_s));
        if (torque >= 0) enable(*r, torque != 0);
    }

    // A Protocol 2.0 write of `data` at `address` to servo `id` (a broadcast writes every servo),
    // read through the servo's registry table.
    void dxl2_write(int id, uint16_t address, std::span<const uint8_t> data) {
        if (id == dxl2::kBroadcastId) {
            for (int i = 0; i < joint_count(m_); ++i)
                for (const auto& d : m_.joints[i].actuator.devices) dxl2_write(d.id, address, data);
            for (const auto& d : m_.gripper.actuator.devices) dxl2_write(d.id, address, data);
            return;
        }
        auto r = find_device(m_, id);
        // An id the model lacks is read through joint 1's table (an arm's servos share one map).
        const registry::ServoModel* s = registry::find_servo(r ? r->act->servo : m_.joints.front().actuator.servo);
        if (!s) return;
        const detail::Dxl2MotionFields f = detail::dxl2_motion_fields(*s, address, data);
        if (!f.goal && !f.profile_velocity && !f.torque) return;
        if (!r) {
            unknown(id);
            return;
        }
        const double max_speed = r->joint < kGripperIndex ? m_.joints[r->joint].max_speed : m_.gripper.max_speed;
        if (f.goal) position(*r, double(*f.goal));
        if (f.profile_velocity) speed(*r, detail::dxl2_profile_speed(*s, *f.profile_velocity, max_speed));
        if (f.torque) enable(*r, *f.torque != 0);
    }

    // A DC joint command on model `m` (the model of the command's arm).
    void dc_command(const Model& m, const dc::JointCommand& c) {
        if (c.instr != dc::Instr::write) return;
        if (c.id == dc::kBroadcastId) {
            for (int i = 0; i < joint_count(m); ++i) {
                dc::JointCommand one = c;
                one.id = uint8_t(m.joints[i].actuator.devices[0].id);
                dc_command(m, one);
            }
            dc::JointCommand g = c;
            g.id = uint8_t(m.gripper.actuator.devices[0].id);
            dc_command(m, g);
            return;
        }
        auto r = find_device(m, c.id);
        if (!r) {
            unknown(c.id);
            return;
        }
        enable(*r, c.enable != 0);
        if (c.enable && c.speed > 0) {
            position(*r, c.position);
            speed(*r, deg_to_rad(c.speed / r->act->speed_units_per_deg_s));
        } else if (c.enable) {
            speed(*r, 0.0);
        }
    }

    TargetsResult res;

private:
    const Model& m_;
};

}  // namespace

TargetsResult targets_of_packet(const Model& model, std::span<const uint8_t> packet) {
    if (std::string why = bus_motion_problem(model); !why.empty()) {
        TargetsResult res;
        res.error = why;
        return res;
    }
    Collector col(model);
    if (model.protocol == Protocol::dynamixel2) {
        const std::string bad = detail::for_each_dxl2_write(
            packet, [&](int id, uint16_t address, std::span<const uint8_t> data) { col.dxl2_write(id, address, data); });
        if (!bad.empty()) col.res.error = bad;  // else keep a tandem pair's disagreement
        return col.res;
    }
    if (model.protocol == Protocol::dynamixel1) {
        auto r = dxl::parse_instruction(packet);
        if (r.status != dxl::ParseStatus::ok || r.packet.bytes.size() != packet.size()) {
            col.res.error = fmt::format("not a valid Dynamixel instruction packet ({})",
                                        r.status == dxl::ParseStatus::ok ? "trailing bytes"
                                                                         : dxl::to_string(r.status));
            return col.res;
        }
        const auto& p = r.packet;
        const auto ins = static_cast<dxl::Instruction>(p.code);
        if (ins == dxl::Instruction::write || ins == dxl::Instruction::reg_write) {
            col.dxl_write(p.id, p.params[0], p.params.subspan(1));
        } else if (ins == dxl::Instruction::sync_write) {
            auto v = dxl::sync_write_view(p);
            for (size_t i = 0; i < v.count; ++i) col.dxl_write(v.id(i), v.address, v.data(i));
        }
        return col.res;
    }
    if (!packet.empty() && packet[0] == dc::kStartCode) {
        auto d = dc::decode_arm_packet(packet);
        if (!d.ok() || d.size != packet.size()) {
            col.res.error = fmt::format("not a valid DC arm packet ({})",
                                        d.ok() ? "trailing bytes" : dc::to_string(d.error));
            return col.res;
        }
        col.res.targets.side = d.value.arm == 1 ? Side::right : Side::left;
        const Model& m = model_for_side(model, col.res.targets.side);
        for (const auto& c : d.value.entries()) col.dc_command(m, c);
        return col.res;
    }
    auto d = dc::decode_joint_request(packet);
    if (!d.ok() || d.size != packet.size()) {
        col.res.error = fmt::format("not a valid DC joint request ({})",
                                    d.ok() ? "trailing bytes" : dc::to_string(d.error));
        return col.res;
    }
    const int arm = dc::arm_of_id(d.value.id);
    if (arm != 0) col.res.targets.side = arm == 1 ? Side::right : Side::left;
    const Model& m = arm == 0 ? model : model_for_side(model, col.res.targets.side);
    col.dc_command(m, d.value);
    return col.res;
}

}  // namespace arm::motion
