#include "arm/protocol/request_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "arm/base/units.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"

namespace arm::motion {

namespace {

// Half a device unit [rad] of an actuator: the rounding of a goal to its raw value.
double half_unit(const Actuator& a) { return deg_to_rad(0.5 / a.units_per_degree); }

bool outside(double angle, double min, double max, double slack) {
    return angle < min - slack || angle > max + slack;
}

void insert_every_device(const Model& model, std::set<int>& ids) {
    for (const auto& j : model.joints)
        for (const auto& d : j.actuator.devices) ids.insert(d.id);
    for (const auto& d : model.gripper.actuator.devices) ids.insert(d.id);
}

void collect_dc_ids(const Model& model, std::span<const uint8_t> p, std::set<int>& ids) {
    if (auto a = dc::decode_arm_packet(p); a.ok()) {
        for (const auto& c : a.value.entries()) ids.insert(c.id);
    } else if (auto j = dc::decode_joint_request(p); j.ok()) {
        if (j.value.id == dc::kBroadcastId) insert_every_device(model, ids);
        else ids.insert(j.value.id);
    }
}

void collect_dxl_ids(const Model& model, std::span<const uint8_t> p, std::set<int>& ids) {
    const auto r = dxl::parse_instruction(p);
    if (r.status != dxl::ParseStatus::ok) return;
    if (r.packet.code == uint8_t(dxl::Instruction::sync_write)) {
        const auto v = dxl::sync_write_view(r.packet);
        for (size_t i = 0; i < v.count; ++i) ids.insert(v.id(i));
    } else if (r.packet.id == dxl::kBroadcastId) {
        insert_every_device(model, ids);
    } else {
        ids.insert(r.packet.id);
    }
}

}  // namespace

std::string limit_violation(const Model& model, const Targets& t) {
    for (int j = 0; j < bus_joint_count(model); ++j) {
        if (!t.q[j]) continue;
        const Joint& jt = model.joints[j];
        if (outside(*t.q[j], jt.min, jt.max, half_unit(jt.actuator)))
            return fmt::format("joint {} ({}) goal {:.3f} deg is outside its limits {:.1f}..{:.1f} deg", j + 1,
                               jt.name, rad_to_deg(*t.q[j]), rad_to_deg(jt.min), rad_to_deg(jt.max));
    }
    const Gripper& g = model.gripper;
    if (t.gripper && outside(*t.gripper, g.min, g.max, half_unit(g.actuator)))
        return fmt::format("gripper goal {:.3f} deg is outside its limits {:.1f}..{:.1f} deg",
                           rad_to_deg(*t.gripper), rad_to_deg(g.min), rad_to_deg(g.max));
    return {};
}

bool goal_inside(const Actuator& a, double min, double max, double angle) {
    return !outside(angle, min, max, half_unit(a));
}

std::pair<int, int> raw_goal_range(const Actuator& a, const BusDevice& d, double min, double max) {
    // Raw positions are linear in the angle, half a unit of slack is half a raw unit.
    const double r1 = angle_to_raw(a, d, min), r2 = angle_to_raw(a, d, max);
    const int lo = static_cast<int>(std::ceil(std::min(r1, r2) - 0.5));
    const int hi = static_cast<int>(std::floor(std::max(r1, r2) + 0.5));
    return {std::max(lo, a.raw_min), std::min(hi, a.raw_max)};
}

void collect_addressed_ids(const Model& model, std::span<const uint8_t> request, std::set<int>& ids) {
    if (model.protocol == Protocol::dc) collect_dc_ids(model, request, ids);
    else collect_dxl_ids(model, request, ids);
}

}  // namespace arm::motion
