// The times of a recording's missed samples, kept as runs of consecutive indexes (sample slots
// of the schedule, or samples taken) so that a long outage costs one entry, not one per sample,
// and written out for the end-of-run summary: "20 ms, 50..80 ms (4)". Times are from the first
// sample. The index, not the time, says what is consecutive: a dead servo's samples each wait
// out its timeouts and come several periods apart, yet are the samples one after the other.
// At most kMaxListedRuns runs are kept (memory and the summary stay bounded over a run of days);
// the rest are counted: ", and 3 more runs (41 times) not listed".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "arm/base/time.hpp"

namespace arm::monitor {

//! The runs TimeRuns lists; later ones are counted only.
inline constexpr std::size_t kMaxListedRuns = 20;

class TimeRuns {
public:
    //! One more time [ns] of index `index` (increasing from one add to the next): the index
    //! after the last one extends the last run, any other starts a run.
    void add(std::int64_t index, Nanos t);
    std::int64_t count() const { return count_; }
    //! "none", or the runs in ms, comma-separated: "20 ms" for one time, "50..80 ms (4)" for a
    //! run of four; ms with at most three decimals; then the runs past kMaxListedRuns counted.
    std::string text() const;

private:
    struct Run {
        Nanos first = 0, last = 0;
        std::int64_t count = 0;
    };
    std::vector<Run> runs_;
    std::int64_t count_ = 0;
    std::int64_t last_index_ = 0;
    std::int64_t more_runs_ = 0, more_times_ = 0;  //!< past kMaxListedRuns: counted, not kept
};

}  // namespace arm::monitor
