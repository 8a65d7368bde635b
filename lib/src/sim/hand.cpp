#include "arm/sim/hand.hpp"

#include <fmt/format.h>

#include <map>

#include "arm/registry/registry.hpp"
#include "arm/sim/servo_lookup.hpp"

namespace arm::sim {

std::optional<double> hand_position(const HandPath& path, Nanos t) {
    if (path.empty() || t < path.front().t) return std::nullopt;
    for (size_t i = 1; i < path.size(); ++i) {
        const HandPoint& a = path[i - 1];
        const HandPoint& b = path[i];
        if (t >= b.t) continue;
        // a.t <= t < b.t, so b.t > a.t: the span is never 0.
        const double f = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
        return a.position + f * (b.position - a.position);
    }
    return path.back().position;
}

bool attach_hands(Bus& bus, const std::vector<HandMove>& moves, std::string& error) {
    std::map<int, HandPath> paths;
    std::map<int, ServoOnBus> targets;
    for (const HandMove& m : moves) {
        auto [it, added] = targets.try_emplace(m.id);
        if (added) it->second = servo_on_bus(bus, m.id);
        const ServoOnBus& t = it->second;
        if (!t.model) {
            error = fmt::format("line {}: id {} is no simulated Dynamixel servo on this bus", m.line, m.id);
            return false;
        }
        const registry::Register* reg = t.model->find("present_position");
        const std::optional<double> factor = reg ? registry::unit_factor(*t.model, *reg) : std::nullopt;
        if (!factor || *factor <= 0) {
            error = fmt::format("line {}: id {} ({}) has no present_position in degrees", m.line, m.id, t.model->name);
            return false;
        }
        const double raw = m.deg / *factor;
        if (raw < static_cast<double>(reg->min) || raw > static_cast<double>(reg->max)) {
            error = fmt::format("line {}: {:g} deg is outside id {}'s present_position, [{:g}, {:g}] deg ({}: {} to {} x {:g} deg)",
                                m.line, m.deg, m.id, static_cast<double>(reg->min) * *factor,
                                static_cast<double>(reg->max) * *factor, t.model->name, reg->min, reg->max, *factor);
            return false;
        }
        HandPath& p = paths[m.id];
        if (!p.empty() && m.t < p.back().t) {
            error = fmt::format("line {}: t {:g} s is before id {}'s previous point", m.line, static_cast<double>(m.t) / 1e9, m.id);
            return false;
        }
        p.push_back({m.t, raw});
    }
    for (auto& [id, path] : paths) {
        const ServoOnBus& t = targets[id];
        if (t.dxl1) t.dxl1->set_hand(std::move(path));
        else t.dxl2->set_hand(std::move(path));
    }
    return true;
}

}  // namespace arm::sim
