// Samples at a fixed rate, the way a recorder or a monitor takes them: sample k is due k periods
// after the start. A sample that ends after the next one's time makes that one late; the
// schedule then skips to the first slot still ahead and counts every slot it skipped as missed,
// so a slow bus shows as missed samples instead of a drifting rate.
#pragma once

#include <cstdint>

#include "arm/base/time.hpp"

namespace arm {

class RateSchedule {
public:
    explicit RateSchedule(Nanos period) : period_(period > 0 ? period : 1) {}

    Nanos period() const { return period_; }
    //! When the next sample is due, from the start [ns].
    Nanos due() const { return next_ * period_; }
    //! The index of the next sample.
    std::int64_t next() const { return next_; }
    //! A sample was taken: it started `started` and ended `ended` ns after the start. Moves to
    //! the next slot not yet past, counting the ones skipped.
    void taken(Nanos started, Nanos ended) {
        if (taken_ == 0) first_start_ = started;
        last_start_ = started;
        ++taken_;
        std::int64_t slot = next_ + 1;
        if (ended > slot * period_) {
            const std::int64_t first_ahead = ended / period_ + 1;
            missed_ += first_ahead - slot;
            slot = first_ahead;
        }
        next_ = slot;
    }
    std::int64_t taken_count() const { return taken_; }
    std::int64_t missed() const { return missed_; }
    //! The rate the samples were taken at [Hz]: the intervals between their starts over the time
    //! from the first start to the last; 0 before the second sample.
    double achieved_hz() const {
        return taken_ > 1 && last_start_ > first_start_
                   ? static_cast<double>(taken_ - 1) * 1e9 / static_cast<double>(last_start_ - first_start_)
                   : 0;
    }

private:
    Nanos period_;
    std::int64_t next_ = 0, taken_ = 0, missed_ = 0;
    Nanos first_start_ = 0, last_start_ = 0;
};

}  // namespace arm
