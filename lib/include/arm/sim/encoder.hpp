// Quadrature encoders and the decoders that count them (thesis 4.1): what arm-encoder-sim
// computes. Plain value types and free functions; no I/O.
//
// Conventions: the encoder phase is measured in x4 edges (quarter cycles) of the motor shaft, so
// one motor turn is 4 * cpr edges and one joint turn 4 * cpr * gear_ratio. Forward motion (phase
// growing) has channel A leading B by 90 electrical degrees; the quadrature state of edge index
// k is k mod 4: 0 = (A0,B0), 1 = (A1,B0), 2 = (A1,B1), 3 = (A0,B1). The index channel is high in
// state 0 of the first cycle of each motor turn (a quarter cycle wide).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "arm/base/checked_int.hpp"
#include "arm/model/model.hpp"

namespace arm {

//! An encoder type: its name and cycles (lines) per revolution.
struct EncoderType {
    std::string name;  //!< "HEDS-5500", "IE2-512"
    int cpr = 0;       //!< cycles per motor revolution (x4 edges = 4 * cpr)
};

//! The built-in encoder types, in a stable order.
const std::vector<EncoderType>& encoder_types();
//! An encoder type by name (case-insensitive; "HEDS5500" and "IE2-515" accepted), or nullopt.
std::optional<EncoderType> find_encoder(std::string_view name);

//! What turns a joint angle into edges: gear ratio and encoder, plus the motor's no-load speed.
struct EncoderDrive {
    EncoderType encoder;
    double gear_ratio = 1;   //!< motor turns per joint turn
    double motor_rpm = 0;    //!< motor no-load speed [rpm] (0 = unknown)
    //! x4 edges per joint degree: 4 * cpr * gear / 360.
    double edges_per_joint_deg() const { return 4.0 * encoder.cpr * gear_ratio / 360.0; }
};

//! The drive of a joint of a model, by joint name (joints and gripper); nullopt if the name is
//! unknown or the joint has no drive train (RX-64 joints).
std::optional<EncoderDrive> drive_of_joint(const Model& model, std::string_view joint_name);

//! The names drive_of_joint accepts: the joints, then the gripper, that have a drive train.
std::vector<std::string> joints_with_drive(const Model& model);

//! Why drive_of_joint(model, joint_name) is nullopt, for a message. A name the model does not
//! have: "no joint named 'X' in model M; joints are A, B, ..." (every joint and the gripper, and
//! which of them have a drive when not all do); a joint without a drive train: "joint 'X' of model
//! M has no DC drive (...)" and the joints that have one, or that none has. The name is quoted
//! with its non-printable bytes escaped.
std::string no_drive_message(const Model& model, std::string_view joint_name);

//! A motion of the joint: joint angle [deg] as a function of time [s].
struct Motion {
    enum class Kind { constant_rpm, trapezoid, profile };
    Kind kind = Kind::constant_rpm;
    double duration_s = 0;  //!< total time simulated [s]
    // constant_rpm
    double motor_rpm = 0;   //!< signed motor speed [rpm]
    double gear_ratio = 1;  //!< to turn motor rpm into joint angle
    // trapezoid: from -> to with speed and acceleration limits (joint side)
    double from_deg = 0, to_deg = 0;
    double max_speed_deg_s = 0;  //!< > 0
    double accel_deg_s2 = 0;     //!< > 0
    // profile: (t [s], angle [deg]) points, strictly increasing t, linear in between
    std::vector<std::pair<double, double>> points;

    double angle_deg(double t) const;  //!< joint angle at time t [deg]
    double peak_speed_deg_s() const;   //!< largest |joint speed| over the motion [deg/s]
    double travel_deg() const;         //!< total |joint angle| covered, both ways [deg]
};

//! A trapezoidal (or triangular, when the distance is short) move; duration = move time.
Motion trapezoid_move(double from_deg, double to_deg, double max_speed_deg_s, double accel_deg_s2);
//! Constant motor speed for `duration_s`.
Motion constant_rpm(double motor_rpm, double gear_ratio, double duration_s);

//! Signal imperfections.
struct Impairments {
    double glitch_rate_hz = 0;   //!< random short pulses per second on A or B, XORed onto the signal
    double glitch_width_s = 50e-9;  //!< width of one glitch [s]
    double phase_error_deg = 0;  //!< B's deviation from 90 electrical degrees behind A [deg]
    uint64_t seed = 1;
};

//! One signal transition.
struct Edge {
    double t = 0;       //!< time [s]
    uint8_t channel = 0;  //!< 0 = A, 1 = B, 2 = index
    uint8_t level = 0;    //!< level after the edge
};

//! The channel levels implied by an x4 edge index (floor of the phase).
struct QuadState {
    uint8_t a = 0, b = 0, z = 0;
};
QuadState quad_state(int64_t edge_index, int cpr);

//! The work of one simulated run, counted before it starts (doubles: a hostile option can ask
//! for more than any integer type holds).
struct EncoderWork {
    double steps = 0;     //!< time steps following the motion
    double edges = 0;     //!< A, B and index edges of the motion
    double glitches = 0;  //!< glitch pulses drawn
    double samples = 0;   //!< samples of the sampled decoder
};
//! The most of each count one run does; past it a run is refused. Measured on an AMD EPYC
//! (arm-encoder-sim --counts-only): 8.9 * 10^7 edges take 1.2 s of CPU, 10^8 decoder samples
//! 0.15 s, so a run within the bounds ends in seconds (a default --rpm run of one second counts
//! 2.2 * 10^5 edges and 4.5 * 10^5 samples).
inline constexpr double kMaxEncoderWork = 1e8;
//! The most lines of text one run writes per output (CSV rows, edge lines): about 250 MB.
inline constexpr double kMaxEncoderLines = 1e7;
EncoderWork encoder_work(const Motion& m, const EncoderDrive& d, const Impairments& imp,
                         double step_s, double sample_rate_hz);

//! Generates the edges of A, B and index for a motion, in time order, calling `sink(edge)` for
//! each (no storage, so long runs stay in constant memory). `step_s` is the time step used to
//! follow the motion (edges inside a step are placed by linear interpolation of the phase).
//! Returns the number of edges of A and B (glitch edges included). The caller bounds the work
//! first (encoder_work); a step count beyond int64 generates nothing.
template <class Sink>
uint64_t generate_edges(const Motion& m, const EncoderDrive& d, const Impairments& imp, double step_s, Sink&& sink);

//! Ideal counters fed with edges: x1 (A rising), x2 (A both), x4 (every A/B edge), signed.
struct IdealCounts {
    int64_t x1 = 0, x2 = 0, x4 = 0;
};

//! The thesis's path: a transition decoder makes a CW or CCW pulse per valid A/B transition,
//! counted by two free-running 16-bit counters (the PIC's Timer1 and Timer0).
struct ThesisCounters {
    uint16_t cw = 0, ccw = 0;
    uint64_t cw_pulses = 0, ccw_pulses = 0;
    uint32_t cw_wraps = 0, ccw_wraps = 0;
    uint64_t illegal = 0;  //!< both channels changed at once (no pulse)
    //! When a counter wrapped [s], every wrap of both in time order (a run within
    //! kMaxEncoderWork edges wraps at most 1e8 / 65,536 = 1,526 times).
    std::vector<double> wrap_times;
    int64_t net() const { return static_cast<int64_t>(cw_pulses) - static_cast<int64_t>(ccw_pulses); }
};

//! A software decoder that samples A and B at a fixed rate and counts state changes.
struct SampledDecoder {
    double sample_rate_hz = 0;
    int64_t count = 0;         //!< decoded x4 count
    uint64_t samples = 0;
    uint64_t illegal = 0;      //!< both channels changed between two samples (2 counts lost)
    uint64_t missed = 0;       //!< |ideal x4 count - decoded| at the end (filled by finish)
};

//! The state of all decoders while edges stream through them.
class DecoderBank {
public:
    DecoderBank(const EncoderDrive& d, double sample_rate_hz);
    void start(const QuadState& s);   //!< the levels before the first edge (default all low)
    void on_edge(const Edge& e);      //!< feed one edge (in time order)
    //! Flush the sampled decoder to t_end and compare it with the ideal x4 count, which is exact:
    //! it sees every edge of the signal.
    void finish(double t_end);
    const IdealCounts& ideal() const { return ideal_; }
    const ThesisCounters& thesis() const { return thesis_; }
    const SampledDecoder& sampled() const { return sampled_; }

private:
    void sample_until(double t);
    void take_sample();
    void level_change(uint8_t ch, uint8_t level, double t);
    EncoderDrive drive_;
    uint8_t a_ = 0, b_ = 0;       // present levels
    uint8_t sa_ = 0, sb_ = 0;     // levels at the last sample
    double next_sample_ = 0;
    IdealCounts ideal_;
    ThesisCounters thesis_;
    SampledDecoder sampled_;
};

//! Summary figures for a drive and a motion.
struct EncoderSummary {
    int counts_per_motor_rev = 0;    //!< x4 counts per motor turn
    double counts_per_joint_deg = 0; //!< x4 counts per joint degree
    double resolution_deg = 0;       //!< joint degrees per x4 count
    double peak_edge_rate_hz = 0;    //!< largest x4 edge rate of the motion [edges/s]
    double wrap_time_s = 0;          //!< time for a 16-bit counter to wrap at the peak rate [s]
    double full_speed_edge_rate_hz = 0;  //!< edge rate at the motor's no-load speed (0 if unknown)
};
EncoderSummary summarize(const EncoderDrive& d, const Motion& m);

//! Levels of A, B and index at the start of a motion (B shifted by the phase error).
QuadState start_state(const Motion& m, const EncoderDrive& d, const Impairments& imp);

//! x4 edge index (floor of the phase) at joint angle `deg` (0 deg = phase 0).
int64_t edge_index_at(const EncoderDrive& d, double deg);

// ---- implementation of generate_edges (a template so the sink call inlines) ----------------

namespace detail {
//! Floor of a phase (exact for the values used here).
inline int64_t ifloor(double x) {
    int64_t i = static_cast<int64_t>(x);
    return (static_cast<double>(i) > x) ? i - 1 : i;
}
inline int64_t imod(int64_t a, int64_t m) {
    int64_t r = a % m;
    return r < 0 ? r + m : r;
}
//! The regular edges (A, B and index) of one step from phase p0 at t0 to p1 at t1 (p1 != p0;
//! phases in x4 edges, times in s), in the order they happen, appended to buf. Transition
//! points: A at odd k, B at even k + delta, index at k = 0 and 1 mod per_rev.
inline void append_step_edges(double p0, double p1, double t0, double t1, double delta,
                              int64_t per_rev, std::vector<Edge>& buf) {
    const bool fwd = p1 > p0;
    const double lo = std::min(p0, p1), hi = std::max(p0, p1);
    int64_t k_first = ifloor(lo - std::fabs(delta)) - 1;
    int64_t k_last = ifloor(hi + std::fabs(delta)) + 1;
    auto at = [&](double p) { return t0 + (p - p0) / (p1 - p0) * (t1 - t0); };
    auto emit = [&](int64_t k) {
        const int64_t r = imod(k, 4);
        if (r == 1 || r == 3) {
            const double p = static_cast<double>(k);
            if (p > lo && p <= hi) {
                // forward: k = 1 -> A rises, 3 -> A falls; backward the reverse
                uint8_t level = (r == 1) == fwd ? 1 : 0;
                buf.push_back({at(p), 0, level});
            }
        } else {
            const double p = static_cast<double>(k) + delta;
            if (p > lo && p <= hi) {
                uint8_t level = (r == 2) == fwd ? 1 : 0;
                buf.push_back({at(p), 1, level});
            }
        }
        const int64_t rr = imod(k, per_rev);
        if (rr == 0 || rr == 1) {
            const double p = static_cast<double>(k);
            if (p > lo && p <= hi) buf.push_back({at(p), 2, static_cast<uint8_t>((rr == 0) == fwd ? 1 : 0)});
        }
    };
    if (fwd) {
        for (int64_t k = k_first; k <= k_last; ++k) emit(k);
    } else {
        for (int64_t k = k_last; k >= k_first; --k) emit(k);
    }
}
}  // namespace detail

template <class Sink>
uint64_t generate_edges(const Motion& m, const EncoderDrive& d, const Impairments& imp, double step_s, Sink&& sink) {
    const double epd = d.edges_per_joint_deg();
    const int64_t per_rev = 4LL * d.encoder.cpr;
    const double delta = imp.phase_error_deg / 90.0;  // B edges shifted by this many x4 edges
    std::mt19937_64 rng(imp.seed);
    std::exponential_distribution<double> gap(imp.glitch_rate_hz > 0 ? imp.glitch_rate_hz : 1.0);
    double next_glitch = imp.glitch_rate_hz > 0 ? gap(rng) : 1e300;
    std::vector<Edge> buf, carry;  // carry: glitch ends that fall after the step
    uint64_t n = 0;
    const bool xor_mode = imp.glitch_rate_hz > 0;
    double t0 = 0;
    double p0 = m.angle_deg(0) * epd;
    // Present levels (for glitches, which toggle a channel and back).
    uint8_t lv[2] = {static_cast<uint8_t>(((detail::imod(detail::ifloor(p0), 4) == 1) || (detail::imod(detail::ifloor(p0), 4) == 2)) ? 1 : 0),
                     static_cast<uint8_t>(((detail::imod(detail::ifloor(p0 - delta), 4) == 2) || (detail::imod(detail::ifloor(p0 - delta), 4) == 3)) ? 1 : 0)};
    const int64_t steps = checked_round<int64_t>(std::ceil(m.duration_s / step_s - 1e-9)).value_or(0);
    for (int64_t s = 1; s <= steps; ++s) {
        const double t1 = std::min(m.duration_s, static_cast<double>(s) * step_s);
        const double p1 = m.angle_deg(t1) * epd;
        buf.clear();
        buf.swap(carry);
        if (p1 != p0) detail::append_step_edges(p0, p1, t0, t1, delta, per_rev, buf);
        bool glitched = !buf.empty() && xor_mode;
        while (next_glitch <= t1) {
            const uint8_t ch = static_cast<uint8_t>(rng() & 1);
            buf.push_back({next_glitch, ch, 2});  // level filled in below, in time order
            buf.push_back({next_glitch + imp.glitch_width_s, ch, 3});
            next_glitch += gap(rng);
            glitched = true;
        }
        if (glitched) {
            std::stable_sort(buf.begin(), buf.end(), [](const Edge& a, const Edge& b) { return a.t < b.t; });
        }
        for (Edge& e : buf) {
            if (e.t > t1 && s < steps) {
                carry.push_back(e);  // emitted in time order with the next step's edges
                continue;
            }
            if (e.channel < 2) {
                // With glitches the observed signal is the ideal one XOR the glitch pulses: every
                // edge, regular or glitch, toggles what is there.
                if (xor_mode) e.level = static_cast<uint8_t>(lv[e.channel] ^ 1);
                lv[e.channel] = e.level;
                ++n;
            }
            sink(e);
        }
        t0 = t1;
        p0 = p1;
    }
    return n;
}

}  // namespace arm
