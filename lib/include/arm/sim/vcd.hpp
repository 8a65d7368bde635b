// A joint encoder's signals as a Value Change Dump (IEEE 1364 §18, the format GTKWave,
// PulseView and sigrok-cli read): A, B and the index Z, and the thesis decoder's CW and CCW
// pulses as a pulse former makes them for the PIC's counters. The writer does no I/O: it
// appends the text to a buffer the caller drains.
#pragma once

#include <cstdint>
#include <string>

#include "arm/sim/encoder.hpp"

namespace arm {

//! Writes the VCD of one encoder run, edge by edge in time order: one wire each for A (`!`),
//! B (`"`), Z (`#`), CW (`$`) and CCW (`%`), their start values in $dumpvars at #0, then each
//! change under its time stamp (strictly increasing). The motion's t = 0 is kLeadNs into the
//! dump, so no change shares the time of $dumpvars.
//!
//! CW and CCW are what a pulse former between the decoder and the counters gives: each
//! decoder event starts a pulse kPulseNs wide (a non-retriggerable monostable, its RC set to
//! 1 µs). The counters (the PIC18F4520's Timer0 and Timer1 on T0CKI / T1CKI, asynchronous
//! external clock) need every input high and low for at least 0.5 Tcy + 20 ns = 120 ns at
//! 20 MHz (datasheet, Timer0/Timer1 external clock requirements), so 1 µs is well clear of it,
//! and it fits between the edges of the fastest joint (the wrist's IE2-512 at 8,500 rpm:
//! 290,133 edges/s, one every 3.4 µs). An event that comes while its line is high, or less
//! than kCounterMinNs after the line fell, makes no pulse (the former cannot, and the counter
//! could not count it): lost_pulses() counts those.
class EncoderVcd {
public:
    static constexpr long long kPulseNs = 1000;      //!< width of a CW or CCW pulse [ns]
    static constexpr long long kCounterMinNs = 120;  //!< the counters' least high and low time [ns]
    static constexpr long long kLeadNs = 1000;       //!< where the motion's t = 0 lies [ns]

    //! The dump's time unit [ns]: 100 ns, so that a long move stays few samples for a viewer
    //! (sigrok-cli turns the dump into samples at this rate) while every edge of the built-in
    //! drives keeps its place (the fastest come 3.4 µs apart); 10 ns with glitches, so that
    //! their 50 ns keep their width.
    static long long timescale_ns_for(const Impairments& imp);

    //! The header and the start values; times are written in units of `timescale_ns`, which
    //! divides kPulseNs and kLeadNs.
    EncoderVcd(const QuadState& start, long long timescale_ns);
    //! One edge; `pulse` > 0 when the thesis decoder emitted a CW pulse on it, < 0 a CCW pulse.
    void edge(const Edge& e, int pulse);
    //! Ends the dump after the motion's last instant t_end [s] and any pulse still high.
    void finish(double t_end);

    //! The text written since the last clear (the caller writes it out, then clears).
    const std::string& text() const { return text_; }
    void clear() { text_.clear(); }
    //! Decoder events that made no pulse (see the class comment).
    uint64_t lost_pulses() const { return lost_; }

private:
    struct Line {
        char id = 0;
        bool high = false;
        long long fell = -(1LL << 40);  // when it last went low (or will) [units]
    };
    long long units(double t_s) const;
    void end_pulses_until(long long t);
    void stamp(long long t);
    std::string text_;
    long long unit_ns_ = 1, last_ = 0;  // the time unit [ns], the last stamp [units]
    Line cw_, ccw_;
    uint64_t lost_ = 0;
};

}  // namespace arm
