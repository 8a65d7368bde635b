// A bus of registry servos (servo_bus.hpp).
#include "arm/sim/servo_bus.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/dxl2_servo.hpp"
#include "arm/sim/dxl1_servo.hpp"

namespace arm::sim {
namespace {

std::vector<std::string_view> split(std::string_view text, char sep) {
    std::vector<std::string_view> out;
    for (size_t at = 0;;) {
        const size_t end = text.find(sep, at);
        out.push_back(text.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at));
        if (end == std::string_view::npos) return out;
        at = end + 1;
    }
}

bool parse_id(std::string_view s, int& id) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
    return ec == std::errc() && p == s.data() + s.size() && id >= 0 && id <= dxl2::kMaxId;
}

// "3" or "1-4" into `ids`; false when it is neither.
bool parse_ids(std::string_view s, std::vector<int>& ids) {
    const size_t dash = s.find('-');
    int first = 0, last = 0;
    if (dash == std::string_view::npos) {
        if (!parse_id(s, first)) return false;
        last = first;
    } else if (!parse_id(s.substr(0, dash), first) || !parse_id(s.substr(dash + 1), last) || last < first) {
        return false;
    }
    for (int id = first; id <= last; ++id) ids.push_back(id);
    return true;
}

// "57600": a rate the model's Baud Rate register can be set for.
bool parse_baud(std::string_view s, const registry::ServoModel& m, int& baud, std::string& error) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), baud);
    if (ec != std::errc() || p != s.data() + s.size() || baud <= 0) {
        error = fmt::format("'@{}' is not a baud rate in bit/s", s);
        return false;
    }
    if (!m.baud_value_for(baud)) {
        error = fmt::format("{} has no baud rate {} bit/s", m.name, baud);
        return false;
    }
    return true;
}

// Model names hold dashes ("XM430-W350"), ids ranges do too: the model is what comes before
// the last ':'.
bool add_item(std::string_view item, std::vector<ServoGroup>& groups, std::string& error) {
    const size_t colon = item.rfind(':');
    if (colon != std::string_view::npos) {
        const std::string name(item.substr(0, colon));
        const registry::ServoModel* m = registry::find_servo(name);
        if (!m) {
            error = fmt::format("no servo model named '{}'; the registry has {}", name, registry::servo_names());
            return false;
        }
        if (!servo_simulated(*m)) {
            error = fmt::format("{} is a model the simulator has no servo for (its registry file gives no "
                                "no_load_speed)", m->name);
            return false;
        }
        groups.push_back({m, {}});
        item = item.substr(colon + 1);
    } else if (groups.empty()) {
        error = fmt::format("'{}' names no model: write MODEL:IDS, for example XM430-W350:1-4", item);
        return false;
    }
    if (const size_t at = item.find('@'); at != std::string_view::npos) {
        if (!parse_baud(item.substr(at + 1), *groups.back().model, groups.back().baud, error)) return false;
        item = item.substr(0, at);
    }
    if (!parse_ids(item, groups.back().ids)) {
        error = fmt::format("'{}' is not an id (0 to {}) or a range of ids (A-B)", item, dxl2::kMaxId);
        return false;
    }
    return true;
}

}  // namespace

// A 1.0 servo turns at its no-load speed when told no speed, so the simulator needs that fact.
bool servo_simulated(const registry::ServoModel& model) { return model.protocol == 2 || model.no_load_rpm > 0; }

std::vector<ServoGroup> parse_servo_list(std::string_view text, std::string& error) {
    std::vector<ServoGroup> groups;
    for (std::string_view item : split(text, ',')) {
        if (!add_item(item, groups, error)) return {};
    }
    // Two servos of one protocol with one id collide on every reply: a setup mistake here. (A 1.0
    // and a 2.0 servo may share an id: each answers only its own protocol.)
    std::vector<std::pair<int, int>> seen;  // (protocol, id)
    for (const ServoGroup& g : groups) {
        for (int id : g.ids) {
            const std::pair<int, int> key{g.model->protocol, id};
            if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
                error = fmt::format("id {} is given twice for Protocol {}.0 servos", id, g.model->protocol);
                return {};
            }
            seen.push_back(key);
        }
    }
    return groups;
}

std::unique_ptr<Bus> make_servo_bus(const std::vector<ServoGroup>& groups, const BusOptions& options) {
    auto bus = std::make_unique<Bus>(options);
    for (const ServoGroup& g : groups) {
        const auto c = g.model->conversion.find("position_center");
        const int center = c == g.model->conversion.end() ? 0 : static_cast<int>(std::lround(c->second));
        const int baud = g.baud > 0 ? g.baud : options.baud;
        for (int id : g.ids) {
            if (g.model->protocol == 2) {
                bus->add_device(std::make_unique<Dxl2Servo>(*g.model, static_cast<uint8_t>(id), baud, center, options.timed));
            } else {
                bus->add_device(std::make_unique<Dxl1Servo>(*g.model, static_cast<uint8_t>(id), center, baud, options.timed));
            }
        }
    }
    return bus;
}

}  // namespace arm::sim
