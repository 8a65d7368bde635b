// Motion-command records on a Protocol 2.0 arm model (issue 15): each joint's servo is a registry
// model (Actuator.servo), whose table gives the registers, their sizes and ranges. Facts: ROBOTIS
// e-manual, docs/en/dxl/protocol2.md (SYNC_WRITE, BULK_WRITE) and docs/en/dxl/x/xm430-w350.md
// (Goal Position(116), Profile Velocity(112), Torque Enable(64)).
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "arm/base/units.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "protocol/command_servo.hpp"
#include "protocol/servo_registers.hpp"

namespace arm::motion::detail {

namespace {

using registry::Register;
using registry::ServoModel;

// One servo's share of a move: its id, its servo model, and the raw values to write.
struct ServoWrite {
    int id = 0;
    const ServoModel* servo = nullptr;
    int64_t goal = 0;
    std::optional<int64_t> profile;  // profile_velocity with speed=
};

// A joint, or the gripper, and the angle it goes to.
struct Goal {
    const Actuator* act;
    double q;
    double max_speed;  // [rad/s]
    int what;          // joint index, kGripperIndex = gripper
};

// 6 deg/s per rev/min: profile_velocity's unit is rev/min (xm430-w350.md: 0.229 rev/min).
constexpr double kDegPerSPerRpm = 6.0;

const ServoModel* servo_of(const Actuator& act, int id, Result& error) {
    const ServoModel* s = registry::find_servo(act.servo);
    if (!s) error = fmt::format("id {} has no registry servo model (Protocol 2.0 joints name one: servo = \"XM430-W350\")", id);
    return s;
}

// profile_velocity for a joint speed [rad/s] (xm430-w350.md, Profile Velocity(112): velocity-based
// profile, the profile's maximum velocity in 0.229 rev/min; 0 is an infinite velocity, so a speed
// that rounds to 0 is sent as 1, the slowest there is).
Result profile_value(const ServoModel& s, const Goal& g, double speed, int64_t& out) {
    if (speed > g.max_speed * (1 + 1e-9))
        return fmt::format("speed {:.3f} deg/s for {} is above its limit {:.3f} deg/s", rad_to_deg(speed),
                           what_name(g.what), rad_to_deg(g.max_speed));
    const Register* reg = s.find("profile_velocity");
    const auto rpm_per_unit = reg ? registry::unit_factor(s, *reg) : std::nullopt;
    if (!rpm_per_unit) return fmt::format("the {} has no profile_velocity register in rev/min", s.name);
    if (!(speed > 0))
        return "speed=0 cannot be sent to a Protocol 2.0 servo (profile_velocity 0 means an infinite velocity); "
               "give a speed above 0";
    out = std::max<int64_t>(1, std::llround(rad_to_deg(speed) / (*rpm_per_unit * kDegPerSPerRpm)));
    return std::nullopt;
}

Result goals_of(const Model& m, const Command& c, std::vector<Goal>& goals) {
    if (c.kind == Kind::move) {
        for (int i = 0; i < joint_count(m); ++i) {
            const Joint& j = m.joints[size_t(i)];
            if (auto e = check_joint(j, i, c.q[size_t(i)])) return e;
            goals.push_back({&j.actuator, c.q[size_t(i)], j.max_speed, i});
        }
    } else if (c.kind == Kind::joint) {
        const Joint& j = m.joints[size_t(c.joint - 1)];
        if (auto e = check_joint(j, c.joint - 1, c.angle)) return e;
        goals.push_back({&j.actuator, c.angle, j.max_speed, c.joint - 1});
    } else {
        const double a = c.gripper == GripperTarget::open    ? m.gripper.open
                         : c.gripper == GripperTarget::close ? m.gripper.close
                                                             : c.angle;
        if (auto e = check_gripper(m.gripper, a)) return e;
        goals.push_back({&m.gripper.actuator, a, m.gripper.max_speed, kGripperIndex});
    }
    return std::nullopt;
}

Result servo_writes(const Command& c, const std::vector<Goal>& goals, std::vector<ServoWrite>& out) {
    for (const Goal& g : goals) {
        for (const BusDevice& dev : g.act->devices) {
            Result e;
            ServoWrite w{dev.id, servo_of(*g.act, dev.id, e), 0, std::nullopt};
            if (!w.servo) return e;
            int raw = 0;
            if (auto err = raw_position(*g.act, dev, g.q, g.what, raw)) return err;
            w.goal = raw;
            if (c.speed) {
                int64_t p = 0;
                if (auto err = profile_value(*w.servo, g, *c.speed, p)) return err;
                w.profile = p;
            }
            out.push_back(w);
        }
    }
    return std::nullopt;
}

// The bytes of one servo's write: [profile_velocity] goal_position, each checked against its
// register's range, from `start` (the first register's address); the two must be adjacent.
Result write_data(const ServoWrite& w, uint16_t& start, Bytes& data) {
    const Register* goal = w.servo->find("goal_position");
    if (!goal) return fmt::format("the {} has no goal_position register", w.servo->name);
    data.clear();
    start = goal->address;
    if (w.profile) {
        const Register* prof = w.servo->find("profile_velocity");
        if (prof->address + prof->size != goal->address)
            return fmt::format("the {}'s profile_velocity does not end where goal_position starts", w.servo->name);
        if (auto e = write_bytes(*w.servo, *prof, long(*w.profile), data)) return fmt::format("id {}: {}", w.id, *e);
        start = prof->address;
    }
    Bytes g;
    if (auto e = write_bytes(*w.servo, *goal, long(w.goal), g)) return fmt::format("id {}: {}", w.id, *e);
    data.insert(data.end(), g.begin(), g.end());
    return std::nullopt;
}

// One packet for the move: a WRITE for one servo (answered with a status the sender can check),
// a SYNC_WRITE when every servo writes the same address and length, else a BULK_WRITE
// (protocol2.md: a SYNC_WRITE writes one address and length on every servo it names).
Result motion_packet(const std::vector<ServoWrite>& writes, Bytes& p) {
    std::vector<dxl2::BulkWriteEntry> entries;
    bool same = true;
    for (const ServoWrite& w : writes) {
        dxl2::BulkWriteEntry e{uint8_t(w.id), 0, {}};
        if (auto err = write_data(w, e.address, e.data)) return err;
        if (!entries.empty() && (e.address != entries[0].address || e.data.size() != entries[0].data.size()))
            same = false;
        entries.push_back(std::move(e));
    }
    if (entries.size() == 1) {
        p = dxl2::write(entries[0].id, entries[0].address, entries[0].data);
    } else if (same) {
        std::vector<dxl2::SyncWriteEntry> sync;
        for (auto& e : entries) sync.push_back({e.id, std::move(e.data)});
        p = dxl2::sync_write(entries[0].address, uint16_t(sync[0].data.size()), sync);
    } else {
        p = dxl2::bulk_write(entries);
    }
    return std::nullopt;
}

Result encode_motion(const Model& m, const Command& c, Bytes& p) {
    std::vector<Goal> goals;
    std::vector<ServoWrite> writes;
    if (auto e = goals_of(m, c, goals)) return e;
    if (auto e = servo_writes(c, goals, writes)) return e;
    return motion_packet(writes, p);
}

// ---- raw commands --------------------------------------------------------------------------

// The ids a raw command names (none for a broadcast or an id-less one).
std::vector<int> ids_of(const Command& c) {
    std::vector<int> ids;
    for (auto [id, v] : c.sync) ids.push_back(id);
    ids.insert(ids.end(), c.ids.begin(), c.ids.end());
    for (const BulkEntry& b : c.bulk) ids.push_back(b.id);
    if (ids.empty() && c.id != dxl2::kBroadcastId && c.kind != Kind::action) ids.push_back(c.id);
    return ids;
}

// Whether the command names registers (and so needs a servo's table).
bool names_registers(Kind k) {
    switch (k) {
        case Kind::read: case Kind::write: case Kind::reg_write: case Kind::sync_write: case Kind::torque:
        case Kind::sync_read: case Kind::fast_sync_read: case Kind::bulk_read: case Kind::fast_bulk_read:
        case Kind::bulk_write: return true;
        default: return false;
    }
}

const Actuator* actuator_of_id(const Model& m, int id) {
    for (const Joint& j : m.joints)
        for (const BusDevice& d : j.actuator.devices)
            if (d.id == id) return &j.actuator;
    for (const BusDevice& d : m.gripper.actuator.devices)
        if (d.id == id) return &m.gripper.actuator;
    return nullptr;
}

// The servo model whose table names the command's registers: that of every id it names (of every
// servo of the model for a broadcast), which must be one model.
Result raw_servo(const Model& m, const Command& c, const ServoModel*& out) {
    std::vector<int> ids = ids_of(c);
    if (ids.empty())
        for (const Joint& j : m.joints) ids.push_back(j.actuator.devices.front().id);
    out = nullptr;
    for (int id : ids) {
        const Actuator* act = actuator_of_id(m, id);
        if (!act) {
            if (!names_registers(c.kind)) continue;  // a PING or REBOOT needs no table
            return fmt::format("id {} is no servo of model {}: its registers are not known", id, m.name);
        }
        Result e;
        const ServoModel* s = servo_of(*act, id, e);
        if (!s) return e;
        if (out && out != s)
            return fmt::format("the servos the command names are different models ({}, {}): send one command per "
                               "model",
                               out->name, s->name);
        out = s;
    }
    if (!out) out = registry::find_servo(m.joints.front().actuator.servo);
    if (!out) return fmt::format("model {} names no registry servo for joint 1", m.name);
    return std::nullopt;
}

}  // namespace

Result encode_dxl2_arm(const Model& m, const Command& c, Bytes& out, std::vector<size_t>* ends) {
    Bytes p;
    Result e;
    try {
        if (c.kind == Kind::move || c.kind == Kind::joint || c.kind == Kind::gripper) {
            e = encode_motion(m, c, p);
        } else {
            const ServoModel* servo = nullptr;
            e = raw_servo(m, c, servo);
            if (!e) e = encode_dxl2(*servo, c, p);
        }
    } catch (const std::invalid_argument&) {
        // The builders refuse a packet above 1024 bytes (DynamixelSDK's TXPACKET_MAX_LEN).
        e = fmt::format("'{}' would make a packet longer than {} bytes", to_string(c.kind), dxl2::kMaxPacketSize);
    }
    if (e) return e;
    out.insert(out.end(), p.begin(), p.end());
    if (ends) ends->push_back(out.size());
    return std::nullopt;
}

// ---- the writes of a packet -----------------------------------------------------------------

Dxl2MotionFields dxl2_motion_fields(const ServoModel& servo, uint16_t address, std::span<const uint8_t> data) {
    Dxl2MotionFields f;
    const auto whole = [&](const char* name) -> std::optional<int64_t> {
        const Register* r = servo.find(name);
        if (!r || r->address < address || r->address + r->size > address + data.size()) return std::nullopt;
        return registry::decode_value(*r, data.subspan(r->address - address, r->size));
    };
    f.goal = whole("goal_position");
    f.profile_velocity = whole("profile_velocity");
    f.torque = whole("torque_enable");
    return f;
}

std::string for_each_dxl2_write(std::span<const uint8_t> packet,
                                const std::function<void(int, uint16_t, std::span<const uint8_t>)>& write) {
    const dxl2::ParseResult r = dxl2::parse_packet(packet);
    if (r.status != dxl2::ParseStatus::ok || r.frame.size != packet.size())
        return fmt::format("not a valid Protocol 2.0 instruction packet ({})",
                           r.status == dxl2::ParseStatus::ok ? "trailing bytes" : dxl2::to_string(r.status));
    const dxl2::Frame& f = r.frame;
    const std::span<const uint8_t> p(f.params);
    const auto u16 = [&](size_t i) { return uint16_t(p[i] | (p[i + 1] << 8)); };
    using I = dxl2::Instruction;
    const auto ins = static_cast<I>(f.instruction);
    if (ins == I::write || ins == I::reg_write) {
        if (p.size() < 2) return "a WRITE without an address";
        write(f.id, u16(0), p.subspan(2));
    } else if (ins == I::sync_write) {
        // protocol2.md, Sync Write: address (2), length (2), then ID and length data bytes per servo.
        if (p.size() < 4) return "a SYNC_WRITE without its address and length";
        const uint16_t address = u16(0), len = u16(2);
        if (len == 0 || (p.size() - 4) % (1u + len) != 0) return "a SYNC_WRITE whose entries are not of its length";
        for (size_t i = 4; i < p.size(); i += 1u + len) write(p[i], address, p.subspan(i + 1, len));
    } else if (ins == I::bulk_write) {
        // protocol2.md, Bulk Write: per servo ID, address (2), length (2) and the data.
        for (size_t i = 0; i < p.size();) {
            if (p.size() - i < 5) return "a BULK_WRITE entry cut short";
            const uint16_t address = u16(i + 1), len = u16(i + 3);
            if (p.size() - i - 5 < len) return "a BULK_WRITE entry cut short";
            write(p[i], address, p.subspan(i + 5, len));
            i += 5u + len;
        }
    }
    return {};
}

double dxl2_profile_speed(const ServoModel& servo, int64_t value, double max_speed) {
    const Register* reg = servo.find("profile_velocity");
    const auto rpm_per_unit = reg ? registry::unit_factor(servo, *reg) : std::nullopt;
    if (value == 0 || !rpm_per_unit) return max_speed;
    return deg_to_rad(double(value) * *rpm_per_unit * kDegPerSPerRpm);
}

}  // namespace arm::motion::detail
