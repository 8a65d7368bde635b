#include "arm/monitor/problem_log.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace arm::monitor {

namespace {

std::string samples(std::int64_t n) { return fmt::format("{} sample{}", n, n == 1 ? "" : "s"); }

}  // namespace

bool ProblemLog::add(const std::string& problem) {
    if (problem.empty()) return false;
    ++count_;
    const auto k = std::find_if(kinds_.begin(), kinds_.end(), [&](const Kind& kind) { return kind.text == problem; });
    if (k != kinds_.end()) {
        ++k->samples;
        return false;
    }
    if (kinds_.size() >= kMaxProblemKinds) {
        ++other_;
        return false;
    }
    kinds_.push_back({problem, 1});
    return true;
}

std::string ProblemLog::text() const {
    if (count_ == 0) return "none";
    std::string out;
    for (const Kind& k : kinds_) out += fmt::format("{}{} ({})", out.empty() ? "" : "; ", k.text, samples(k.samples));
    if (other_ > 0) out += fmt::format("; other problems ({})", samples(other_));
    return out;
}

}  // namespace arm::monitor
