// The rules of a timed packet stream (docs/cli.md "Timed packets"): packets whose lines carry
// t=MS are sent at those times, relative to the first timed packet. A stream is timed or not:
// once one joint packet (one that sets a goal position) was timed, every later one must be, and
// once one was sent untimed, none may be; the times never go backwards (equal times are the
// several packets of one record). What arm-send checks before it sends a packet.
#pragma once

#include <optional>
#include <string>

#include "arm/base/time.hpp"

namespace arm::motion {

class TimedStream {
public:
    //! Why a packet with time `t_ms` (none: untimed) cannot come next, or nullopt. A packet
    //! refused leaves the stream as it was.
    std::optional<std::string> admit(std::optional<double> t_ms, bool joint_packet);
    //! When a timed packet admitted is due: `t_ms` after the first timed packet's time [ns].
    Nanos due_ns(double t_ms) const;

private:
    std::optional<double> first_ms_, last_ms_;
    bool timed_joint_ = false, untimed_joint_ = false;
};

}  // namespace arm::motion
