// The request guard (request_guard.hpp): a packet's writes, servo by servo, checked over what is
// known of each servo's control table, and that knowledge kept up to date.
#include "arm/protocol/request_guard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "arm/base/units.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/request_checks.hpp"

namespace arm::motion {

namespace a = dxl::addr;

// What a packet does, servo by servo (servos of the model only: the guard knows no other).
struct RequestGuard::Effects {
    std::string refusal;            //!< the instruction itself is refused (RESET)
    std::vector<Write> now;         //!< writes executed on arrival, in order (WRITE, SYNC_WRITE, ACTION)
    std::vector<Write> registered;  //!< REG_WRITEs, held until an ACTION
    std::vector<int> actioned;      //!< servos an ACTION addresses
};

namespace {

bool covers(const RequestGuard::Write& w, const dxl::Register& r) {
    return w.address < r.address + r.size && r.address < w.address + w.data.size();
}

const dxl::Register& reg(uint8_t address) { return *dxl::register_at(address); }

// Bytes a servo changes by itself when a write covers another register (rx64.cpp): a goal
// position switches the torque on, a max torque is copied to the torque limit. The guard does
// not follow those values: after such a write they are unknown.
void forget_side_effects(const RequestGuard::Write& w, dxl::TableImage& image) {
    const auto forget = [&](const dxl::Register& r) {
        for (unsigned i = 0; i < r.size; ++i) image[r.address + i].reset();
    };
    if (covers(w, reg(a::goal_position))) forget(reg(a::torque_enable));
    if (covers(w, reg(a::max_torque)) && !covers(w, reg(a::torque_limit))) forget(reg(a::torque_limit));
}

std::string joint_label(const Model& m, int joint) {
    return joint < kGripperIndex ? fmt::format("joint {} ({})", joint + 1, m.joints[joint].name)
                               : std::string("the gripper");
}

}  // namespace

RequestGuard::RequestGuard(const Model& model) : model_(model) {
    const auto add = [&](int joint, const Actuator& act, double min, double max) {
        for (const BusDevice& d : act.devices) servos_[d.id] = Servo{joint, &act, &d, min, max, {}, std::nullopt, false};
    };
    for (int j = 0; j < joint_count(model); ++j) add(j, model.joints[j].actuator, model.joints[j].min, model.joints[j].max);
    add(kGripperIndex, model.gripper.actuator, model.gripper.min, model.gripper.max);
}

const RequestGuard::Servo* RequestGuard::servo(int id) const {
    const auto it = servos_.find(id);
    return it == servos_.end() ? nullptr : &it->second;
}

const dxl::TableImage* RequestGuard::image(int id) const {
    const Servo* s = servo(id);
    return s ? &s->image : nullptr;
}

RequestGuard::Effects RequestGuard::effects(std::span<const uint8_t> packet) const {
    Effects e;
    const dxl::ParseResult r = dxl::parse_instruction(packet);
    if (r.status != dxl::ParseStatus::ok) return e;
    const dxl::PacketView& p = r.packet;
    std::vector<int> ids;
    if (p.id == dxl::kBroadcastId)
        for (const auto& [id, s] : servos_) ids.push_back(id);
    else if (servo(p.id))
        ids.push_back(p.id);
    const auto write_of = [&](int id) { return Write{id, p.params[0], {p.params.begin() + 1, p.params.end()}}; };
    switch (static_cast<dxl::Instruction>(p.code)) {
        case dxl::Instruction::write:
            for (int id : ids) e.now.push_back(write_of(id));
            break;
        case dxl::Instruction::reg_write:
            for (int id : ids) e.registered.push_back(write_of(id));
            break;
        case dxl::Instruction::sync_write: {
            const dxl::SyncWriteView v = dxl::sync_write_view(p);
            for (size_t i = 0; i < v.count; ++i)
                if (servo(v.id(i))) e.now.push_back({v.id(i), v.address, {v.data(i).begin(), v.data(i).end()}});
            break;
        }
        case dxl::Instruction::action:
            for (int id : ids) {
                e.actioned.push_back(id);
                if (const auto& w = servo(id)->registered) e.now.push_back(*w);
            }
            break;
        case dxl::Instruction::reset:
            if (!ids.empty())
                e.refusal = fmt::format("RESET of id {}: a factory reset sets id 1 and baud rate 34 (57,142 "
                                        "bit/s), taking the servo off the model's bus",
                                        ids.front());
            break;
        default: break;
    }
    return e;
}

// One write to one servo, over its table as the packet's earlier writes leave it (`after`, which
// receives the table this write leaves).
std::string RequestGuard::check_write(const Servo& s, const Write& w, std::map<int, dxl::TableImage>& after) const {
    dxl::TableImage image = after.count(w.id) ? after.at(w.id) : s.image;
    std::vector<dxl::TouchedRegister> touched;
    if (auto e = dxl::touched_registers(w.address, w.data, image, touched)) return fmt::format("id {}: {}", w.id, *e);
    for (const dxl::TouchedRegister& t : touched) {
        const dxl::Register& r = *t.reg;
        if (r.safety == dxl::Safety::addressing)
            return fmt::format("writes {} of id {}: the servo would leave the model's bus", r.name, w.id);
        if (!t.value)
            return fmt::format("writes part of {} (address {}, {} bytes) of id {}, whose other byte is not known "
                               "(neither written nor read in this run): the value it leaves cannot be checked; "
                               "write the whole register",
                               r.name, int(r.address), int(r.size), w.id);
        if (auto e = dxl::check_write_value(r, *t.value)) return fmt::format("id {}: {}", w.id, *e);
        if (r.safety != dxl::Safety::limited) continue;
        const auto [lo, hi] = raw_goal_range(*s.actuator, *s.device, s.joint_min, s.joint_max);
        const int joint = s.joint;
        if (r.address == a::goal_position && !goal_inside(*s.actuator, s.joint_min, s.joint_max,
                                                          raw_to_angle(*s.actuator, *s.device, *t.value)))
            return fmt::format("goal_position {} of id {} is {} at {:.3f} deg, outside its limits {:.1f}..{:.1f} deg",
                               *t.value, w.id, joint_label(model_, joint),
                               rad_to_deg(raw_to_angle(*s.actuator, *s.device, *t.value)), rad_to_deg(s.joint_min),
                               rad_to_deg(s.joint_max));
        if ((r.address == a::cw_angle_limit && *t.value > lo) || (r.address == a::ccw_angle_limit && *t.value < hi))
            return fmt::format("{} = {} of id {} would refuse goals inside the limits of {} (raw {}..{}; both "
                               "angle limits 0 is wheel mode)",
                               r.name, *t.value, w.id, joint_label(model_, joint), lo, hi);
    }
    for (size_t i = 0; i < w.data.size(); ++i) image[w.address + i] = w.data[i];
    forget_side_effects(w, image);
    after[w.id] = image;
    return {};
}

// The tandem pairs whose goal position or moving speed the packet's writes touch must agree on
// both afterwards: goals as joint angles within one device unit, speeds equal.
std::string RequestGuard::check_tandem(const std::map<int, dxl::TableImage>& after,
                                       const std::vector<Write>& writes) const {
    const auto image_of = [&](int id) -> const dxl::TableImage& {
        return after.count(id) ? after.at(id) : servo(id)->image;
    };
    for (int j = 0; j <= joint_count(model_); ++j) {
        const Actuator& act = j < joint_count(model_) ? model_.joints[j].actuator : model_.gripper.actuator;
        const int index = j < joint_count(model_) ? j : kGripperIndex;
        if (act.devices.size() != 2) continue;
        const BusDevice &d0 = act.devices[0], &d1 = act.devices[1];
        for (const uint8_t address : {a::goal_position, a::moving_speed}) {
            const dxl::Register& r = reg(address);
            const bool touched = std::any_of(writes.begin(), writes.end(), [&](const Write& w) {
                return (w.id == d0.id || w.id == d1.id) && covers(w, r);
            });
            if (!touched) continue;
            const std::optional<int> v0 = dxl::register_value(r, image_of(d0.id));
            const std::optional<int> v1 = dxl::register_value(r, image_of(d1.id));
            const std::string pair = fmt::format("the tandem servos {} and {} of {}", d0.id, d1.id, joint_label(model_, index));
            if (!v0 || !v1)
                return fmt::format("sets {} of one of {} without the other, whose {} is not known: both must move "
                                   "together (write both in one packet)",
                                   r.name, pair, r.name);
            if (address == a::moving_speed && *v0 != *v1)
                return fmt::format("would leave {} with different moving speeds, {} and {}", pair, *v0, *v1);
            const double q0 = raw_to_angle(act, d0, *v0), q1 = raw_to_angle(act, d1, *v1);
            if (address == a::goal_position && std::abs(q0 - q1) > deg_to_rad(1.0 / act.units_per_degree) * 1.0000001)
                return fmt::format("would leave {} with goals that disagree, {:.3f} and {:.3f} deg: they would fight "
                                   "on one shaft",
                                   pair, rad_to_deg(q0), rad_to_deg(q1));
        }
    }
    return {};
}

std::string RequestGuard::check(std::span<const uint8_t> packet) const {
    const TargetsResult t = targets_of_packet(model_, packet);
    if (!t.ok()) return t.error;
    if (std::string v = limit_violation(model_, t.targets); !v.empty()) return v;
    if (model_.protocol != Protocol::dynamixel1) return {};
    const Effects e = effects(packet);
    if (!e.refusal.empty()) return e.refusal;
    for (int id : e.actioned)
        if (servo(id)->registered_unknown)
            return fmt::format("ACTION to id {}, whose registered write is not known (its REG_WRITE was not answered "
                               "cleanly)",
                               id);
    std::map<int, dxl::TableImage> after;
    for (const Write& w : e.now)
        if (std::string r = check_write(*servo(w.id), w, after); !r.empty()) return r;
    for (const Write& w : e.registered) {
        std::map<int, dxl::TableImage> held;  // checked on the table as it is; again at its ACTION
        if (std::string r = check_write(*servo(w.id), w, held); !r.empty()) return r;
    }
    return check_tandem(after, e.now);
}

void RequestGuard::forget(const Write& w) {
    dxl::TableImage& image = servos_.at(w.id).image;
    for (size_t i = 0; i < w.data.size() && w.address + i < image.size(); ++i) image[w.address + i].reset();
    forget_side_effects(w, image);
}

void RequestGuard::sent(std::span<const uint8_t> packet, SendOutcome outcome) {
    if (model_.protocol != Protocol::dynamixel1) return;
    const dxl::ParseResult r = dxl::parse_instruction(packet);
    if (r.status != dxl::ParseStatus::ok) return;
    Effects e = effects(packet);
    if (r.packet.code == uint8_t(dxl::Instruction::reset))  // sent with --unsafe: nothing is known
        for (auto& [id, s] : servos_)
            if (r.packet.id == dxl::kBroadcastId || r.packet.id == id) {
                s.image = {};
                s.registered.reset();
                s.registered_unknown = false;
            }
    for (int id : e.actioned) {
        // A failed ACTION may or may not have fired the registered write (or one the guard did not see).
        servos_.at(id).registered.reset();
        servos_.at(id).registered_unknown = outcome == SendOutcome::failed;
    }
    for (const Write& w : e.now) {
        Servo& s = servos_.at(w.id);
        // A write nobody confirmed to an EEPROM byte is not taken while the servo's lock is set.
        const bool eeprom_unsure = outcome == SendOutcome::unconfirmed && s.image[a::lock] != 0;
        if (outcome == SendOutcome::failed || w.address + w.data.size() > s.image.size()) {
            forget(w);
            continue;
        }
        for (size_t i = 0; i < w.data.size(); ++i)
            s.image[w.address + i] = eeprom_unsure && w.address + i < a::ram_start ? std::nullopt
                                                                                     : std::optional<uint8_t>(w.data[i]);
        forget_side_effects(w, s.image);
    }
    for (const Write& w : e.registered) {
        Servo& s = servos_.at(w.id);
        s.registered_unknown = outcome == SendOutcome::failed;
        s.registered = s.registered_unknown ? std::nullopt : std::optional<Write>(w);
    }
}

void RequestGuard::read_reply(std::span<const uint8_t> request, std::span<const uint8_t> reply) {
    const dxl::ParseResult q = dxl::parse_instruction(request);
    const dxl::ParseResult s = dxl::parse_status(reply);
    if (model_.protocol != Protocol::dynamixel1 || q.status != dxl::ParseStatus::ok ||
        s.status != dxl::ParseStatus::ok || q.packet.code != uint8_t(dxl::Instruction::read) ||
        s.packet.id != q.packet.id || s.packet.params.size() != q.packet.params[1] || s.packet.code != 0)
        return;
    const auto it = servos_.find(q.packet.id);
    if (it == servos_.end()) return;
    const unsigned address = q.packet.params[0];
    for (size_t i = 0; i < s.packet.params.size() && address + i < it->second.image.size(); ++i)
        it->second.image[address + i] = s.packet.params[i];
}

}  // namespace arm::motion
