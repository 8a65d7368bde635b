#include "arm/base/latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace arm {

Nanos LatencyStats::percentile(double p) const {
    if (values_.empty()) return 0;
    std::vector<Nanos> sorted = values_;
    std::sort(sorted.begin(), sorted.end());
    const double n = static_cast<double>(sorted.size());
    const double rank = std::ceil(std::clamp(p, 0.0, 1.0) * n);  // 1-based, nearest rank
    const auto index = static_cast<size_t>(std::max(1.0, rank)) - 1;
    return sorted[std::min(index, sorted.size() - 1)];
}

}  // namespace arm
