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

void TimeRuns::add(std::int64_t index, Nanos t) {
    const bool continues = count_ > 0 && index == last_index_ + 1;
    ++count_;
    last_index_ = index;
    if (continues && more_runs_ == 0) {
        runs_.back().last = t;
        ++runs_.back().count;
    } else if (continues) {
        ++more_times_;  // the last run is one of those not listed
    } else if (runs_.size() < kMaxListedRuns) {
        runs_.push_back({t, t, 1});
    } else {
        ++more_runs_;
        ++more_times_;
    }
}

std::string TimeRuns::text() const {
    if (runs_.empty()) return "none";
    std::string out;
    for (const Run& r : runs_) {
        if (!out.empty()) out += ", ";
        out += r.count == 1 ? fmt::format("{} ms", ms(r.first)) : fmt::format("{}..{} ms ({})", ms(r.first), ms(r.last), r.count);
    }
    if (more_runs_ > 0)
        out += fmt::format(", and {} more run{} ({} time{}) not listed", more_runs_, more_runs_ == 1 ? "" : "s", more_times_,
                           more_times_ == 1 ? "" : "s");
    return out;
}

}  // namespace arm::monitor
