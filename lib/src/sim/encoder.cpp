// Quadrature encoders and decoders; see arm/sim/encoder.hpp.
#include "arm/sim/encoder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "arm/base/number_range.hpp"

namespace arm {

const std::vector<EncoderType>& encoder_types() {
    // Table 2.3: HEDS-5500 A12 (500 cycles per turn) on the first four joints, IE2-512 (512) on
    // the wrist and gripper (the thesis misprints it as "IE2-515").
    static const std::vector<EncoderType> types{{"HEDS-5500", 500}, {"IE2-512", 512}};
    return types;
}

namespace {
std::string canon(std::string_view s) {
    std::string out;
    for (char c : s)
        if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return out;
}
}  // namespace

std::optional<EncoderType> find_encoder(std::string_view name) {
    std::string c = canon(name);
    if (c == "HEDS5500A12") c = "HEDS5500";
    if (c == "IE2515") c = "IE2512";
    for (const auto& t : encoder_types())
        if (canon(t.name) == c) return t;
    return std::nullopt;
}

namespace {

// The drive trains by name, in the model's order: the joints, then the gripper.
std::vector<std::pair<std::string, const DriveTrain*>> named_drives(const Model& model) {
    std::vector<std::pair<std::string, const DriveTrain*>> drives;
    for (const auto& j : model.joints) drives.emplace_back(j.name, &j.drive);
    drives.emplace_back(model.gripper.name, &model.gripper.drive);
    return drives;
}

// A drive train an encoder can be simulated on: a gear and an encoder (RX-64 joints have none).
bool has_drive(const DriveTrain& dt) { return dt.gear_ratio > 0 && dt.encoder_cpr > 0; }

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

}  // namespace

std::vector<std::string> joints_with_drive(const Model& model) {
    std::vector<std::string> names;
    for (const auto& [name, dt] : named_drives(model))
        if (has_drive(*dt)) names.push_back(name);
    return names;
}

std::string no_drive_message(const Model& model, std::string_view joint_name) {
    std::vector<std::string> all;
    bool known = false;
    for (const auto& [name, dt] : named_drives(model)) {
        all.push_back(name);
        known = known || name == joint_name;
    }
    const std::vector<std::string> driven = joints_with_drive(model);
    const std::string with_drive = driven.empty() ? "none of them has a DC drive (gear and encoder)"
                                                  : "those with a DC drive are " + joined(driven);
    if (!known) {
        return fmt::format("no joint named {} in model {}; joints are {}{}", printable_quote(joint_name),
                           model.name, joined(all), driven.size() == all.size() ? "" : "; " + with_drive);
    }
    return fmt::format("joint {} of model {} has no DC drive (gear and encoder) to simulate; {}",
                       printable_quote(joint_name), model.name,
                       driven.empty() ? "no joint of the model has one"
                                      : "the joints with one are " + joined(driven));
}

std::optional<EncoderDrive> drive_of_joint(const Model& model, std::string_view joint_name) {
    const DriveTrain* dt = nullptr;
    for (const auto& [name, train] : named_drives(model))
        if (!dt && name == joint_name) dt = train;
    if (!dt || !has_drive(*dt)) return std::nullopt;
    EncoderDrive d;
    auto type = find_encoder(dt->encoder);
    d.encoder = type ? *type : EncoderType{dt->encoder, dt->encoder_cpr};
    d.encoder.cpr = dt->encoder_cpr;  // the model's figure wins over the type's default
    d.gear_ratio = dt->gear_ratio;
    d.motor_rpm = dt->no_load_rpm;
    return d;
}

double Motion::angle_deg(double t) const {
    t = std::clamp(t, 0.0, duration_s);
    switch (kind) {
        case Kind::constant_rpm:
            // motor rpm -> joint deg/s: rpm / 60 turns/s * 360 deg / gear
            return motor_rpm / 60.0 * 360.0 / gear_ratio * t;
        case Kind::trapezoid: {
            const double dist = std::fabs(to_deg - from_deg);
            const double sgn = to_deg >= from_deg ? 1.0 : -1.0;
            const double a = accel_deg_s2;
            double v = max_speed_deg_s;
            double ta = v / a;
            if (a * ta * ta > dist) {  // triangular: never reaches max speed
                ta = std::sqrt(dist / a);
                v = a * ta;
            }
            const double tc = (dist - a * ta * ta) / v;  // cruise time
            double s;
            if (t < ta) {
                s = 0.5 * a * t * t;
            } else if (t < ta + tc) {
                s = 0.5 * a * ta * ta + v * (t - ta);
            } else {
                const double td = std::min(t - ta - tc, ta);
                s = 0.5 * a * ta * ta + v * tc + v * td - 0.5 * a * td * td;
            }
            return from_deg + sgn * std::min(s, dist);
        }
        case Kind::profile: {
            if (points.empty()) return 0;
            if (t <= points.front().first) return points.front().second;
            auto it = std::upper_bound(points.begin(), points.end(), t,
                                       [](double x, const std::pair<double, double>& p) { return x < p.first; });
            if (it == points.end()) return points.back().second;
            const auto& b = *it;
            const auto& a = *(it - 1);
            return a.second + (b.second - a.second) * (t - a.first) / (b.first - a.first);
        }
    }
    return 0;
}

double Motion::peak_speed_deg_s() const {
    switch (kind) {
        case Kind::constant_rpm:
            return std::fabs(motor_rpm / 60.0 * 360.0 / gear_ratio);
        case Kind::trapezoid: {
            const double dist = std::fabs(to_deg - from_deg);
            return std::min(max_speed_deg_s, std::sqrt(dist * accel_deg_s2));
        }
        case Kind::profile: {
            double peak = 0;
            for (size_t i = 1; i < points.size(); ++i)
                peak = std::max(peak, std::fabs(points[i].second - points[i - 1].second) /
                                          (points[i].first - points[i - 1].first));
            return peak;
        }
    }
    return 0;
}

double Motion::travel_deg() const {
    switch (kind) {
        case Kind::constant_rpm:
            return peak_speed_deg_s() * duration_s;
        case Kind::trapezoid:
            return std::fabs(to_deg - from_deg);
        case Kind::profile: {
            double travel = 0;
            for (size_t i = 1; i < points.size(); ++i)
                travel += std::fabs(points[i].second - points[i - 1].second);
            return travel;
        }
    }
    return 0;
}

EncoderWork encoder_work(const Motion& m, const EncoderDrive& d, const Impairments& imp,
                         double step_s, double sample_rate_hz) {
    EncoderWork w;
    w.steps = std::ceil(m.duration_s / step_s);
    // x4 edges of A and B, and the index's two per motor turn (4 * cpr edges).
    w.edges = m.travel_deg() * d.edges_per_joint_deg() * (1.0 + 2.0 / (4.0 * d.encoder.cpr));
    w.glitches = imp.glitch_rate_hz * m.duration_s;
    w.samples = sample_rate_hz * m.duration_s;
    return w;
}

Motion trapezoid_move(double from_deg, double to_deg, double max_speed_deg_s, double accel_deg_s2) {
    Motion m;
    m.kind = Motion::Kind::trapezoid;
    m.from_deg = from_deg;
    m.to_deg = to_deg;
    m.max_speed_deg_s = max_speed_deg_s;
    m.accel_deg_s2 = accel_deg_s2;
    const double dist = std::fabs(to_deg - from_deg);
    double v = max_speed_deg_s, ta = v / accel_deg_s2;
    if (accel_deg_s2 * ta * ta > dist) {
        ta = std::sqrt(dist / accel_deg_s2);
        v = accel_deg_s2 * ta;
    }
    m.duration_s = dist > 0 ? 2 * ta + (dist - accel_deg_s2 * ta * ta) / v : 0;
    return m;
}

Motion constant_rpm(double motor_rpm, double gear_ratio, double duration_s) {
    Motion m;
    m.kind = Motion::Kind::constant_rpm;
    m.motor_rpm = motor_rpm;
    m.gear_ratio = gear_ratio;
    m.duration_s = duration_s;
    return m;
}

QuadState quad_state(int64_t k, int cpr) {
    const int64_t r = detail::imod(k, 4);
    QuadState s;
    s.a = (r == 1 || r == 2) ? 1 : 0;
    s.b = (r == 2 || r == 3) ? 1 : 0;
    s.z = detail::imod(k, 4LL * cpr) == 0 ? 1 : 0;
    return s;
}

int64_t edge_index_at(const EncoderDrive& d, double deg) { return detail::ifloor(deg * d.edges_per_joint_deg()); }

namespace {
// Gray-code position of (a, b): 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1).
inline int gray(uint8_t a, uint8_t b) { return a ? (b ? 2 : 1) : (b ? 3 : 0); }
}  // namespace

DecoderBank::DecoderBank(const EncoderDrive& d, double sample_rate_hz) : drive_(d) {
    sampled_.sample_rate_hz = sample_rate_hz;
    next_sample_ = 0;
}

void DecoderBank::start(const QuadState& s) {
    a_ = sa_ = s.a;
    b_ = sb_ = s.b;
}

QuadState start_state(const Motion& m, const EncoderDrive& d, const Impairments& imp) {
    const double p0 = m.angle_deg(0) * d.edges_per_joint_deg();
    QuadState s = quad_state(detail::ifloor(p0), d.encoder.cpr);
    s.b = quad_state(detail::ifloor(p0 - imp.phase_error_deg / 90.0), d.encoder.cpr).b;
    return s;
}

void DecoderBank::take_sample() {
    // One sample of the present levels, compared with the previous sample.
    const int g0 = gray(sa_, sb_), g1 = gray(a_, b_);
    const int step = (g1 - g0 + 4) % 4;
    if (step == 1) {
        ++sampled_.count;
    } else if (step == 3) {
        --sampled_.count;
    } else if (step == 2) {
        ++sampled_.illegal;  // both changed: direction unknown, two counts lost
    }
    sa_ = a_;
    sb_ = b_;
}

void DecoderBank::sample_until(double t) {
    if (sampled_.sample_rate_hz <= 0) return;
    const double period = 1.0 / sampled_.sample_rate_hz;
    while (next_sample_ < t) {
        take_sample();
        ++sampled_.samples;
        next_sample_ = static_cast<double>(sampled_.samples) * period;
    }
}

void DecoderBank::level_change(uint8_t ch, uint8_t level, double t) {
    const uint8_t a0 = a_, b0 = b_;
    if (ch == 0) a_ = level; else b_ = level;
    const int step = (gray(a_, b_) - gray(a0, b0) + 4) % 4;
    const int dir = step == 1 ? 1 : (step == 3 ? -1 : 0);
    if (dir == 0) {
        ++thesis_.illegal;  // no change, or both (cannot happen edge by edge)
        return;
    }
    ideal_.x4 += dir;
    if (ch == 0) {
        ideal_.x2 += dir;
        if (b0 == 0) ideal_.x1 += dir;  // A's transitions while B is low: one per cycle
    }
    // The thesis's decoder board: one CW or CCW pulse per transition, into two 16-bit counters.
    if (dir > 0) {
        ++thesis_.cw_pulses;
        if (++thesis_.cw == 0) {
            ++thesis_.cw_wraps;
            thesis_.wrap_times.push_back(t);
        }
    } else {
        ++thesis_.ccw_pulses;
        if (++thesis_.ccw == 0) {
            ++thesis_.ccw_wraps;
            thesis_.wrap_times.push_back(t);
        }
    }
}

void DecoderBank::on_edge(const Edge& e) {
    sample_until(e.t);
    if (e.channel < 2) level_change(e.channel, e.level, e.t);
}

void DecoderBank::finish(double t_end) {
    sample_until(t_end + 1e-12);
    if (sampled_.sample_rate_hz > 0) take_sample();  // the levels at the end, after the last edge
    const int64_t diff = ideal_.x4 - sampled_.count;
    sampled_.missed = static_cast<uint64_t>(diff < 0 ? -diff : diff);
}

EncoderSummary summarize(const EncoderDrive& d, const Motion& m) {
    EncoderSummary s;
    s.counts_per_motor_rev = 4 * d.encoder.cpr;
    s.counts_per_joint_deg = d.edges_per_joint_deg();
    s.resolution_deg = 1.0 / s.counts_per_joint_deg;
    s.peak_edge_rate_hz = m.peak_speed_deg_s() * s.counts_per_joint_deg;
    s.wrap_time_s = s.peak_edge_rate_hz > 0 ? 65536.0 / s.peak_edge_rate_hz : 0;
    s.full_speed_edge_rate_hz = d.motor_rpm / 60.0 * s.counts_per_motor_rev;
    return s;
}

}  // namespace arm
