#include "arm/protocol/timed_stream.hpp"

#include <fmt/format.h>

#include <limits>

#include "arm/base/checked_int.hpp"
#include "arm/records/time_field.hpp"

namespace arm::motion {

namespace {
constexpr Nanos kMaxNanos = std::numeric_limits<Nanos>::max();
}  // namespace

std::optional<std::string> TimedStream::admit(std::optional<double> t_ms, bool joint_packet) {
    if (!t_ms) {
        if (joint_packet && timed_joint_)
            return "a joint packet without t=MS in a timed stream (every joint packet of a stream "
                   "carries its time, or none does)";
        if (joint_packet) untimed_joint_ = true;
        return std::nullopt;
    }
    if (joint_packet && untimed_joint_)
        return fmt::format("a joint packet with {} after joint packets without one (every joint "
                           "packet of a stream carries its time, or none does)",
                           records::time_field(*t_ms));
    if (last_ms_ && *t_ms < *last_ms_)
        return fmt::format("{} is before the previous packet's {} (times must not go backwards)",
                           records::time_field(*t_ms), records::time_field(*last_ms_));
    if (!first_ms_) first_ms_ = t_ms;
    last_ms_ = t_ms;
    timed_joint_ = timed_joint_ || joint_packet;
    return std::nullopt;
}

Nanos TimedStream::due_ns(double t_ms) const {
    // kTimeMs bounds t at 1e12 ms = 1e18 ns, inside the 9.2e18 ns a signed 64-bit count holds.
    return clamped_round<Nanos>((t_ms - first_ms_.value_or(t_ms)) * 1e6, 0, kMaxNanos);
}

}  // namespace arm::motion
