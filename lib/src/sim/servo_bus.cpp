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

std::unique_ptr<Bus> make_servo_bus(const std::vector<ServoGroup>& groups, const BusOptions& options,
                                    const std::vector<ServoFault>& faults) {
    auto bus = std::make_unique<Bus>(options);
    for (const ServoGroup& g : groups) {
        const auto c = g.model->conversion.find("position_center");
        const int center = c == g.model->conversion.end() ? 0 : static_cast<int>(std::lround(c->second));
        const int baud = g.baud > 0 ? g.baud : options.baud;
        for (int id : g.ids) {
            if (g.model->protocol == 2) {
                auto servo = std::make_unique<Dxl2Servo>(*g.model, static_cast<uint8_t>(id), baud, center, options.timed);
                for (const ServoFault& f : faults)
                    if (f.id == id) servo->raise_hardware_error_at(f.bits, f.at);
                bus->add_device(std::move(servo));
            } else {
                bus->add_device(std::make_unique<Dxl1Servo>(*g.model, static_cast<uint8_t>(id), center, baud, options.timed));
            }
        }
    }
    return bus;
}

namespace {

const ServoGroup* group_of(const std::vector<ServoGroup>& groups, int id) {
    for (const ServoGroup& g : groups)
        if (g.model->protocol == 2 && std::find(g.ids.begin(), g.ids.end(), id) != g.ids.end()) return &g;
    return nullptr;
}

//! The bits of "overheating+overload" by the names of `reg`'s flags; nullopt naming the unknown one.
std::optional<uint8_t> flag_bits(const registry::Register& reg, std::string_view names, std::string& error) {
    uint8_t bits = 0;
    for (;;) {
        const size_t plus = names.find('+');
        const std::string_view name = names.substr(0, plus);
        if (name.empty()) {
            error = "a flag name is missing (ID:FLAG[+FLAG][@S])";
            return std::nullopt;
        }
        const auto it = std::find_if(reg.flags.begin(), reg.flags.end(), [&](const auto& f) { return f.second == name; });
        if (it == reg.flags.end() || it->first > 7) {
            std::string known;
            for (const auto& [bit, flag] : reg.flags) known += (known.empty() ? "" : ", ") + flag;
            error = fmt::format("'{}' is no bit of hardware_error_status (its bits: {})", name, known);
            return std::nullopt;
        }
        bits = static_cast<uint8_t>(bits | (1u << it->first));
        if (plus == std::string_view::npos) break;
        names = names.substr(plus + 1);
    }
    return bits;
}

}  // namespace

std::vector<ServoFault> parse_fault_list(std::string_view text, const std::vector<ServoGroup>& groups, std::string& error) {
    std::vector<ServoFault> faults;
    while (!text.empty()) {
        const size_t comma = text.find(',');
        const std::string_view item = text.substr(0, comma);
        text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
        const size_t colon = item.find(':');
        ServoFault f;
        const std::string_view id_text = item.substr(0, colon);
        const auto [end, ec] = std::from_chars(id_text.data(), id_text.data() + id_text.size(), f.id);
        if (colon == std::string_view::npos || ec != std::errc{} || end != id_text.data() + id_text.size()) {
            error = fmt::format("'{}' is not ID:FLAG[@SECONDS]", item);
            return {};
        }
        const ServoGroup* g = group_of(groups, f.id);
        const registry::Register* reg = g ? g->model->find("hardware_error_status") : nullptr;
        if (!reg) {
            error = fmt::format("'{}': id {} is no Protocol 2.0 servo of --servos (1.0 servos have no hardware_error_status)",
                                item, f.id);
            return {};
        }
        std::string_view rest = item.substr(colon + 1);
        const size_t at = rest.find('@');
        if (at != std::string_view::npos) {
            const std::string_view s = rest.substr(at + 1);
            double seconds = -1;
            const auto [e2, ec2] = std::from_chars(s.data(), s.data() + s.size(), seconds);
            // A day at most: a fault later than that is a typing slip, not a test.
            if (ec2 != std::errc{} || e2 != s.data() + s.size() || !(seconds >= 0 && seconds <= 86400)) {
                error = fmt::format("'{}': '@{}' is not a time from 0 to 86400 seconds", item, s);
                return {};
            }
            f.at = static_cast<Nanos>(std::llround(seconds * 1e9));
            rest = rest.substr(0, at);
        }
        const std::optional<uint8_t> bits = flag_bits(*reg, rest, error);
        if (!bits) {
            error = fmt::format("'{}': {}", item, error);
            return {};
        }
        f.bits = *bits;
        faults.push_back(f);
    }
    return faults;
}

}  // namespace arm::sim
