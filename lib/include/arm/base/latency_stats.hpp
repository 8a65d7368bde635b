// Latencies measured one by one (arm-send --clock monotonic: from a leader's read, the t= of a
// packet, to the follower's write of it) and what the summary says of them: count, smallest,
// median, 99th percentile and largest [ns]. Every value is kept (8 bytes a packet: an hour at
// 100 Hz is 2.9 MB), so the percentiles are exact.
#pragma once

#include <cstdint>
#include <vector>

#include "arm/base/time.hpp"

namespace arm {

class LatencyStats {
public:
    void add(Nanos latency) { values_.push_back(latency); }
    std::int64_t count() const { return static_cast<std::int64_t>(values_.size()); }
    //! The value at fraction `p` of the sorted values (0: smallest, 0.5: median, 1: largest), the
    //! nearest rank (the ceil(p x n)-th, at least the first); 0 when there are none.
    Nanos percentile(double p) const;

private:
    std::vector<Nanos> values_;
};

}  // namespace arm
