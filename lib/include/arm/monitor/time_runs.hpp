// The times of a recording's missed samples, kept as runs of consecutive sample slots so that a
// long outage costs one entry, not one per slot, and written out for the end-of-run summary:
// "20 ms, 50..80 ms (4)". Times are from the first sample, on the sample grid of one period.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "arm/base/time.hpp"

namespace arm::monitor {

class TimeRuns {
public:
    explicit TimeRuns(Nanos period) : period_(period > 0 ? period : 1) {}
    //! One more time [ns], not before the last one added; one period after the last run's end
    //! extends that run.
    void add(Nanos t);
    std::int64_t count() const { return count_; }
    //! "none", or the runs in ms, comma-separated: "20 ms" for one time, "50..80 ms (4)" for a
    //! run of four; ms with at most three decimals.
    std::string text() const;

private:
    struct Run {
        Nanos first = 0, last = 0;
        std::int64_t count = 0;
    };
    Nanos period_;
    std::vector<Run> runs_;
    std::int64_t count_ = 0;
};

}  // namespace arm::monitor
