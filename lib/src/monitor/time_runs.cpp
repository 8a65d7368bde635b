#include "arm/monitor/time_runs.hpp"

#include <fmt/format.h>

namespace arm::monitor {

namespace {

// ms with up to three decimals, no trailing zeros: 20, 12.5, 0.001.
std::string ms(Nanos t) {
    std::string s = fmt::format("{:.3f}", static_cast<double>(t) / 1e6);
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
}

}  // namespace

void TimeRuns::add(Nanos t) {
    ++count_;
    // Within half a period of the slot after the run's end: the schedule's slots and a sample's
    // own start both count as that slot.
    if (!runs_.empty()) {
        Run& r = runs_.back();
        const Nanos gap = t - r.last;
        if (gap > period_ / 2 && gap <= period_ + period_ / 2) {
            r.last = t;
            ++r.count;
            return;
        }
    }
    runs_.push_back({t, t, 1});
}

std::string TimeRuns::text() const {
    if (runs_.empty()) return "none";
    std::string out;
    for (const Run& r : runs_) {
        if (!out.empty()) out += ", ";
        out += r.count == 1 ? fmt::format("{} ms", ms(r.first)) : fmt::format("{}..{} ms ({})", ms(r.first), ms(r.last), r.count);
    }
    return out;
}

}  // namespace arm::monitor
