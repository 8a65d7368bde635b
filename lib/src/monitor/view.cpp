#include "arm/monitor/view.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "arm/base/number_range.hpp"
#include "arm/registry/registry.hpp"

namespace arm::monitor {

namespace {

constexpr size_t kCurrent = quantity_index("current");
constexpr size_t kLoad = quantity_index("load");
constexpr size_t kHardwareError = quantity_index("hardware_error");

double t_ms(const Sample& s) { return static_cast<double>(s.t) / 1e6; }

std::string unit_of(const WatchPlan& plan, size_t i) {
    const registry::Register* r = plan.registers[i];
    if (!r) return "";
    const registry::Unit* u = registry::find_unit(r->unit);
    return u && registry::physical_value(*plan.model, *r, 0) ? u->symbol : "";
}

std::string json_string(std::string_view text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        // Control bytes and, since a port's name or a message need not be UTF-8, every byte
        // above 0x7F as its own code point: the line stays valid JSON whatever it carries.
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E) {
            out += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
            continue;
        }
        out += c;
    }
    return out + "\"";
}

//! RFC 4180: a field with a comma, a quote or a line break in quotes, its quotes doubled.
std::string csv_field(std::string_view text) {
    if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
    std::string out = "\"";
    for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

//! The text cut to `width` columns, a cut one ending in '~'.
std::string fit(std::string text, size_t width) {
    if (text.size() <= width) return text;
    if (width == 0) return "";
    text.resize(width - 1);
    return text + "~";
}

//! The current or, for models without one, the load, with its unit: one column for both.
std::string effort_text(const WatchPlan& plan, const Sample& sample) {
    for (size_t i : {kCurrent, kLoad}) {
        const std::string v = quantity_text(plan, sample, i);
        if (!v.empty()) return v + unit_of(plan, i);
    }
    return "-";
}

std::string cell(const WatchPlan& plan, const Sample& sample, size_t i) {
    const std::string v = quantity_text(plan, sample, i);
    return v.empty() ? "-" : v;
}

}  // namespace

std::string quantity_text(const WatchPlan& plan, const Sample& sample, size_t i) {
    const registry::Register* r = plan.registers[i];
    if (!r || !sample.raw[i]) return "";
    if (const std::optional<double> v = registry::physical_value(*plan.model, *r, *sample.raw[i]))
        return fmt::format("{:.{}f}", *v, kQuantities[i].decimals);
    return fmt::format("{}", *sample.raw[i]);
}

std::string quantity_unit(std::span<const WatchPlan> plans, size_t i) {
    for (const WatchPlan& p : plans)
        if (p.registers[i]) return unit_of(p, i);
    return "";
}

std::string errors_text(const WatchPlan& plan, const Sample& sample) {
    if (sample.state == SampleState::no_reply) return "no reply";
    // A problem names the port, which may hold any byte: never a control byte on a terminal.
    if (sample.state != SampleState::ok) return printable_text(sample.problem);
    const std::string faults = fault_text(plan, sample);
    return faults.empty() ? "none" : faults;
}

std::string table_view(const RunStatus& st, std::span<const WatchPlan> plans, std::span<const Sample> samples,
                       int width) {
    const auto w = static_cast<size_t>(std::max(width, 1));
    std::string out = fit(fmt::format("arm-monitor {} {} bit/s  {:.1f} of {:.1f} Hz  sample {}  missed {}  {:.1f} s",
                                      st.port, st.baud, st.achieved_hz, st.rate_hz, st.samples, st.missed,
                                      static_cast<double>(st.t) / 1e9),
                          w) + "\n";
    // The titles, then their units on a line of their own: a unit in the title would widen the
    // narrow columns (TEMP[degC]) and leave the errors less room.
    constexpr const char* kRow = "{:>3} {:<10} {:>9} {:>8} {:>9} {:>5} {:>4} {:>3} {}";
    constexpr size_t kVolt = quantity_index("voltage"), kTemp = quantity_index("temperature");
    out += fit(fmt::format(kRow, "ID", "MODEL", "POS", "VEL", "CUR|LOAD", "VOLT", "TEMP", "MOV", "ERRORS"), w) + "\n";
    std::string units = fmt::format(kRow, "", "", quantity_unit(plans, 0), quantity_unit(plans, 1), "",
                                    quantity_unit(plans, kVolt), quantity_unit(plans, kTemp), "", "");
    units.erase(units.find_last_not_of(' ') + 1);
    out += fit(units, w) + "\n";
    for (size_t k = 0; k < plans.size() && k < samples.size(); ++k) {
        const WatchPlan& p = plans[k];
        const Sample& s = samples[k];
        const std::string row =
            fmt::format(kRow, p.id, fit(p.model->name, 10), cell(p, s, 0), cell(p, s, 1), effort_text(p, s),
                        cell(p, s, kVolt), cell(p, s, kTemp), cell(p, s, quantity_index("moving")), "");
        // The errors are cut first; a terminal narrower than the fixed columns cuts the row.
        const size_t room = w > row.size() ? w - row.size() : 0;
        out += fit(row + fit(errors_text(p, s), room), w) + "\n";
    }
    return out;
}

std::string plain_line(const WatchPlan& plan, const Sample& s) {
    std::string out = fmt::format("t_ms={:.1f} id={} model={} state={}", t_ms(s), plan.id, plan.model->name, to_string(s.state));
    for (size_t i = 0; i < kQuantityCount; ++i) {
        if (i == kHardwareError) continue;  // said by errors=, by name
        const std::string v = quantity_text(plan, s, i);
        if (v.empty()) continue;
        const std::string unit = unit_of(plan, i);
        out += unit.empty() ? fmt::format(" {}={}", kQuantities[i].name, v) : fmt::format(" {}={} {}", kQuantities[i].name, v, unit);
    }
    // One token (no_reply), printable, and no '=' that would read as another key.
    std::string errors = errors_text(plan, s);
    for (char& c : errors)
        if (c == ' ' || c == '=') c = '_';
    return out + " errors=" + errors;
}

std::string csv_header(std::span<const WatchPlan> plans) {
    std::string out = "t_ms,id,model,state";
    for (size_t i = 0; i < kQuantityCount; ++i) {
        const std::string unit = quantity_unit(plans, i);
        out += unit.empty() ? fmt::format(",{}", kQuantities[i].name) : fmt::format(",{}[{}]", kQuantities[i].name, unit);
    }
    return out + ",errors";
}

std::string csv_row(const WatchPlan& plan, const Sample& s) {
    std::string out = fmt::format("{:.1f},{},{},{}", t_ms(s), plan.id, csv_field(plan.model->name), to_string(s.state));
    for (size_t i = 0; i < kQuantityCount; ++i) out += "," + quantity_text(plan, s, i);
    return out + "," + csv_field(errors_text(plan, s));
}

std::string json_line(const WatchPlan& plan, const Sample& s) {
    std::string out = fmt::format("{{\"t_ms\":{:.1f},\"id\":{},\"model\":{},\"state\":\"{}\"", t_ms(s), plan.id,
                                  json_string(plan.model->name), to_string(s.state));
    for (size_t i = 0; i < kQuantityCount; ++i) {
        const std::string v = quantity_text(plan, s, i);
        if (v.empty()) continue;
        out += fmt::format(",\"{}\":{{\"raw\":{},\"value\":{},\"unit\":{}}}", kQuantities[i].name, *s.raw[i], v,
                           json_string(unit_of(plan, i)));
    }
    return out + ",\"errors\":" + json_string(errors_text(plan, s)) + "}";
}

}  // namespace arm::monitor
