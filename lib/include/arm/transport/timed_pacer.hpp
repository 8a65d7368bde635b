// Sending the packets of a timed stream (docs/cli.md "Timed packets") at their times. The wait
// runs on two monotonic clocks at once: the transport's (a real port's is the steady clock; the
// in-process simulator's is simulated, advanced by pause()) and the steady clock itself, so a
// trajectory of 2.5 s takes 2.5 s on hardware and on the simulated bus alike, and the simulated
// servos move for the same 2.5 s of their own time.
#pragma once

#include <functional>

#include "arm/transport/port.hpp"

namespace arm {

class TimedPacer {
public:
    explicit TimedPacer(Transport& transport) : transport_(transport) {}
    //! Waits until `due_ns` after the first call (which starts both clocks and returns at once)
    //! on both clocks; returns early, false, once `stopped` says so (checked every 50 ms).
    bool wait_until(Nanos due_ns, const std::function<bool()>& stopped = {});
    //! Waits until the steady clock (CLOCK_MONOTONIC) reads `steady_due` [ns], the transport's
    //! clock advanced by the same span (the simulator's servos move for the time waited, as
    //! they do in wait_until); at once when it is past. false once `stopped` says so.
    bool wait_until_steady(Nanos steady_due, const std::function<bool()>& stopped = {});

private:
    bool wait_both(Nanos transport_due, Nanos steady_due, const std::function<bool()>& stopped);
    Transport& transport_;
    bool started_ = false;
    Nanos transport_start_ = 0, steady_start_ = 0;
};

}  // namespace arm
