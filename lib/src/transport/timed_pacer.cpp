#include "arm/transport/timed_pacer.hpp"

#include <algorithm>

#include "arm/transport/fd_io.hpp"

namespace arm {

namespace {

// The longest sleep between two looks at `stopped`: a SIGINT during a long gap of a timed
// stream stops it within this [ns].
constexpr Nanos kStopPoll = 50'000'000;

}  // namespace

bool TimedPacer::wait_until(Nanos due_ns, const std::function<bool()>& stopped) {
    if (!started_) {
        started_ = true;
        transport_start_ = transport_.now();
        steady_start_ = detail::steady_now();
    }
    return wait_both(transport_start_ + due_ns, steady_start_ + due_ns, stopped);
}

bool TimedPacer::wait_until_steady(Nanos steady_due, const std::function<bool()>& stopped) {
    const Nanos span = steady_due - detail::steady_now();
    if (span <= 0) return !(stopped && stopped());
    return wait_both(transport_.now() + span, steady_due, stopped);
}

bool TimedPacer::wait_both(Nanos transport_due, Nanos steady_due, const std::function<bool()>& stopped) {
    for (;;) {
        if (stopped && stopped()) return false;
        const Nanos transport_left = transport_due - transport_.now();
        const Nanos steady_left = steady_due - detail::steady_now();
        if (transport_left <= 0 && steady_left <= 0) return true;
        // The simulator's clock jumps ahead in pause(); a real port's pause() sleeps on the
        // steady clock, after which nothing is left on either.
        if (transport_left > 0) transport_.pause(std::min(transport_left, kStopPoll));
        else detail::steady_pause(std::min(steady_left, kStopPoll));
    }
}

}  // namespace arm
