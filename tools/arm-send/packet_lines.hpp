// What both of arm-send's sessions (an arm model's, and Protocol 2.0 servos without an arm) print
// a packet with: arm-packet-decode's line without its origin, and the bytes in hex; and their
// end-of-run summaries.
#pragma once

#include <fmt/format.h>

#include <cstdio>
#include <span>
#include <string>
#include <string_view>

#include "arm/base/latency_stats.hpp"
#include "arm/records/hex_line.hpp"
#include "arm/transport/bus_master.hpp"

namespace armsend {

// arm-packet-decode starts a line with the capture offset and direction ("@0 > "): arm-send's
// own "#N >" / "#N <" prefix says both.
inline std::string strip_origin(std::string s) {
    if (s.starts_with("@")) {
        const size_t sp = s.find(' ');
        s.erase(0, sp == std::string::npos ? s.size() : sp + 1);
        if (s.size() >= 2 && (s[0] == '>' || s[0] == '<') && s[1] == ' ') s.erase(0, 2);
    }
    return s;
}

inline std::string hex_of(std::span<const std::uint8_t> b) {
    std::string s;
    arm::records::append_hex_bytes(s, b, false);
    return s;
}

// What the bus met, summed over every transaction, for a run that retried or rejected a reply
// (a clean run appends nothing): a JSON object or a "summary ..." line.
inline void append_bus_summary(fmt::memory_buffer& out, const arm::BusTotals& t, bool json) {
    if (t.corrupt == 0 && t.attempts == t.transactions) return;
    auto it = std::back_inserter(out);
    if (json)
        fmt::format_to(it, "{{\"summary\":{{\"transactions\":{},\"attempts\":{},\"failed\":{},\"corrupt\":{},"
                           "\"wrong_shape\":{},\"request_corrupt\":{}}}}}\n",
                       t.transactions, t.attempts, t.failed, t.corrupt, t.wrong_shape, t.request_corrupt);
    else
        fmt::format_to(it, "summary transactions={} attempts={} failed={} corrupt={} wrong_shape={} request_corrupt={}\n",
                       t.transactions, t.attempts, t.failed, t.corrupt, t.wrong_shape, t.request_corrupt);
}

// --clock monotonic's last line on standard error: the latency from each timed packet's t= (the
// leader's read, CLOCK_MONOTONIC) to its write, when there were any.
inline void print_latency_line(std::string_view tool, const arm::LatencyStats& latency) {
    if (latency.count() == 0) return;
    const auto ms = [&](double p) { return static_cast<double>(latency.percentile(p)) / 1e6; };
    fmt::print(stderr, "{}: latency from t= (CLOCK_MONOTONIC) to the write: {} packets, min {:.3f} ms, median "
                       "{:.3f} ms, p99 {:.3f} ms, max {:.3f} ms\n",
               tool, latency.count(), ms(0), ms(0.5), ms(0.99), ms(1));
}

// --keep-going's last line on standard error.
inline void print_keep_going_summary(std::string_view tool, long sent, long no_reply, long refused, long error_replies) {
    fmt::print(stderr, "{}: {} sent, {} no reply, {} refused, {} replied with error bits\n", tool, sent, no_reply,
               refused, error_replies);
}

}  // namespace armsend
