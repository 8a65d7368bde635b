// Serving the simulated bus on a pseudo terminal, on the wall clock (arm-bus-sim).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "arm/base/time.hpp"
#include "arm/protocol/socat_log.hpp"
#include "arm/sim/bus.hpp"

namespace arm::sim {

// ---- serving a pty (arm-bus-sim) --------------------------------------------------------

//! The device end of a pseudo terminal: posix_openpt, a raw 8N1 slave that any serial client
//! opens by its path. The simulator keeps its own slave descriptor open so that clients may
//! come and go without hanging the pty up.
class PtyHost {
public:
    //! A new pty, or nullptr with `error` set.
    static std::unique_ptr<PtyHost> open(std::string& error);
    ~PtyHost();
    PtyHost(const PtyHost&) = delete;
    PtyHost& operator=(const PtyHost&) = delete;
    //! The path clients open (/dev/pts/N).
    const std::string& path() const { return path_; }
    //! Makes `link` a symlink to path() (replacing an old symlink there); removed on close.
    bool make_link(const std::string& link, std::string& error);
    int master_fd() const { return master_; }

private:
    PtyHost() = default;
    int master_ = -1, slave_ = -1;
    std::string path_, link_;
};

struct ServeOptions {
    capture::SocatLog* log = nullptr;                      //!< traffic log, or none
    const volatile int* stop = nullptr;           //!< set by a signal handler: stop serving
    //! Paced: the pty's minimum one-way latency to credit [ns] (lib/src/simhost/pacing.hpp,
    //! LatencyCredit; capped at 50 µs; 0 = none).
    Nanos latency_credit = 0;
    //! Called every `tick_period` [ns] of the wall clock (0: never) once the bus has run to that
    //! moment, with the bus's time [ns from the start]: arm-bus-sim --trace samples the servos.
    //! The loop wakes for it even when the line is quiet, so a tick comes late only by the wake-up
    //! latency (the time passed says by how much); ticks missed by a late wake are skipped.
    std::function<void(Nanos)> on_tick;
    Nanos tick_period = 0;
};

//! Serves `bus` on the pty on the wall clock until *stop is set: host bytes are read as they
//! come (ppoll, no busy-wait) and devices' bytes are written when they have arrived on the
//! simulated line, never before (immediately when the bus is untimed; at the nominal baud when
//! timed, each transmission whole when its last byte is due or in two pieces, whichever the
//! client answers sooner, with the last stretch before a delivery, at most 100 µs, spent watching
//! the clock, since a timed ppoll can wake tens of µs late; both the request's start on the line
//! and the delivery shifted by options.latency_credit, the pty's own minimum latency:
//! lib/src/simhost/pacing.hpp). Returns "" or what failed.
std::string serve_pty(Bus& bus, PtyHost& pty, const ServeOptions& options);

}  // namespace arm::sim
