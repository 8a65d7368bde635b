// What arm-bus-sim --pace learns about the machine it runs on (pty_host.cpp, serve_pty): how late
// its timed waits wake, and which way of handing a reply over gets the client's next request
// back sooner. Neither changes when a byte may reach the client (never before its stop bit ends
// on the simulated line); they only decide how close to that moment it gets there.
#pragma once

#include <algorithm>
#include <cstdlib>

#include "arm/transport.hpp"

namespace arm::detail {

//! The longest a paced delivery watches the clock instead of sleeping [ns]. Timer wake-ups later
//! than this are preemption, not timer latency, and spinning longer would take a shared core
//! from the client it serves.
inline constexpr Nanos kMaxSpin = 100'000;

//! How late a timed ppoll wakes, learnt from the wake-ups themselves. Even with 1 ns timer slack
//! a 90 µs ppoll wakes 25-30 µs late on this project's 2-core VM (75 µs with the default 50 µs
//! slack), about three byte times at 1 Mbit/s. So the pacer sleeps until margin() before a
//! delivery is due and watches the clock for the rest. Mean and mean deviation are smoothed as
//! TCP smooths round-trip times (gains 1/8 and 1/4); the margin is mean + 4 dev, which covers
//! about 90-95 % of the wake-ups measured here.
class WakeLateness {
public:
    void observe(Nanos late) {
        late = std::clamp<Nanos>(late, 0, kMaxSpin);
        const Nanos err = late - mean_;
        mean_ += err / 8;
        dev_ += (std::abs(err) - dev_) / 4;
    }
    Nanos margin() const { return std::min<Nanos>(mean_ + 4 * dev_, kMaxSpin); }

private:
    Nanos mean_ = 0, dev_ = 0;  // [ns]
};

//! Two ways to hand a reply over, both never early: whole, in one write when its last byte is
//! due; or early, the bytes that have arrived when its first byte is due, then the rest when the
//! last one is. Which is faster depends on where the client runs, measured on this VM with the
//! bus master's 5 READs: on the simulator's core, whole is faster (1.17x the wire time against
//! 1.26x: the early piece makes the client and the kworker compete with the simulator for that
//! core just before the reply ends); on the other core, early is (1.21x against 1.39x: it wakes
//! that core, which an idle VM core does tens of µs late, before the reply ends). The simulator
//! cannot see the client's core, so it measures the turnaround (from a reply's due time to the
//! client's next request) of each way, keeps the faster one, and tries the other on every
//! kExploreEvery-th reply so that it notices when the client moves.
class DeliveryChooser {
public:
    static constexpr unsigned kExploreEvery = 16;
    //! Turnarounds longer than this are a client doing something else, not a measure [ns].
    static constexpr Nanos kMaxTurnaround = 2'000'000;

    //! The way for the next reply: true = early.
    bool pick() {
        ++count_;
        // Until each way has been measured, alternate.
        if (!seen_[0] || !seen_[1]) return !seen_[1] && seen_[0];
        const bool best = avg_[1] < avg_[0];
        return count_ % kExploreEvery == 0 ? !best : best;
    }
    //! The turnaround of a reply handed over the given way [ns].
    void observe(bool early, Nanos turnaround) {
        if (turnaround < 0 || turnaround > kMaxTurnaround) return;
        const int i = early ? 1 : 0;
        avg_[i] = seen_[i] ? avg_[i] + (turnaround - avg_[i]) / 8 : turnaround;
        seen_[i] = true;
    }
    Nanos average(bool early) const { return avg_[early ? 1 : 0]; }

private:
    Nanos avg_[2] = {0, 0};  // [ns], smoothed with gain 1/8
    bool seen_[2] = {false, false};
    unsigned count_ = 0;
};

}  // namespace arm::detail
