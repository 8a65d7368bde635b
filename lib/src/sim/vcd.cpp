#include "arm/sim/vcd.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

namespace arm {

namespace {

constexpr char kChannelId[] = {'!', '"', '#'};  // A, B, Z: the $var identifiers below
constexpr char kCwId = '$', kCcwId = '%';

// "100ns", "10ns": the $timescale of a unit [ns] (1, 10 or 100 of a unit, as the format allows).
std::string timescale_text(long long unit_ns) {
    if (unit_ns % 1000000 == 0) return fmt::format("{}ms", unit_ns / 1000000);
    if (unit_ns % 1000 == 0) return fmt::format("{}us", unit_ns / 1000);
    return fmt::format("{}ns", unit_ns);
}

}  // namespace

long long EncoderVcd::timescale_ns_for(const Impairments& imp) { return imp.glitch_rate_hz > 0 ? 10 : 100; }

EncoderVcd::EncoderVcd(const QuadState& start, long long timescale_ns) : unit_ns_(timescale_ns) {
    cw_.id = kCwId;
    ccw_.id = kCcwId;
    fmt::format_to(std::back_inserter(text_),
                   "$version arm-encoder-sim (armkit) $end\n$timescale {} $end\n$scope module encoder $end\n"
                   "$var wire 1 ! A $end\n$var wire 1 \" B $end\n$var wire 1 # Z $end\n"
                   "$var wire 1 $ CW $end\n$var wire 1 % CCW $end\n$upscope $end\n$enddefinitions $end\n"
                   "#0\n$dumpvars\n{}!\n{}\"\n{}#\n0$\n0%\n$end\n",
                   timescale_text(unit_ns_), start.a, start.b, start.z);
}

long long EncoderVcd::units(double t_s) const {
    return kLeadNs / unit_ns_ + std::llround(t_s * 1e9 / static_cast<double>(unit_ns_));
}

void EncoderVcd::edge(const Edge& e, int pulse) {
    const long long t = units(e.t);
    end_pulses_until(t);
    stamp(t);
    fmt::format_to(std::back_inserter(text_), "{}{}\n", e.level, kChannelId[e.channel]);
    if (pulse == 0) return;
    Line& line = pulse > 0 ? cw_ : ccw_;
    // Low for at least the counters' least low time, in whole units.
    const long long min_low = (kCounterMinNs + unit_ns_ - 1) / unit_ns_;
    if (line.high || t < line.fell + min_low) {
        ++lost_;
        return;
    }
    fmt::format_to(std::back_inserter(text_), "1{}\n", line.id);
    line.high = true;
    line.fell = t + kPulseNs / unit_ns_;
}

void EncoderVcd::finish(double t_end) {
    // One unit past the last pulse's end (a pulse starts at the latest at t_end), so a viewer
    // shows it fall.
    const long long end = units(t_end) + kPulseNs / unit_ns_ + 1;
    end_pulses_until(end);
    stamp(end);
}

void EncoderVcd::end_pulses_until(long long t) {
    // The pulses that end by t, the earlier first.
    for (;;) {
        Line* first = nullptr;
        for (Line* l : {&cw_, &ccw_})
            if (l->high && l->fell <= t && (!first || l->fell < first->fell)) first = l;
        if (!first) return;
        stamp(first->fell);
        fmt::format_to(std::back_inserter(text_), "0{}\n", first->id);
        first->high = false;
    }
}

void EncoderVcd::stamp(long long t) {
    if (t != last_) {
        fmt::format_to(std::back_inserter(text_), "#{}\n", t);
        last_ = t;
    }
}

}  // namespace arm
