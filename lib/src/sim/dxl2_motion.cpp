// The shaft of a simulated Protocol 2.0 servo (dxl2_motion.hpp).
#include "sim/dxl2_motion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace arm::sim::dxl2sim {
namespace {

// Moving Status bits (_includes/en/dxl/control_table_moving_status.md).
constexpr int kInPosition = 0x01, kProfileOngoing = 0x02;
constexpr int kRectangular = 0x10, kTriangular = 0x20, kTrapezoidal = 0x30;

double factor(const ControlTable& t, const char* key, double fallback) {
    const auto& c = t.model().conversion;
    const auto it = c.find(key);
    return it == c.end() ? fallback : it->second;
}
//! Velocity units (0.229 rpm on the X series) to ticks/s.
double ticks_per_s(const ControlTable& t, double units) {
    return units * factor(t, "velocity_rpm_per_unit", 0.229) / 60.0 * ticks_per_rev(t);
}
//! Acceleration units (214.577 rev/min^2) to ticks/s^2.
double ticks_per_s2(const ControlTable& t, double units) {
    return units * factor(t, "acceleration_rpm2_per_unit", 214.577) / 3600.0 * ticks_per_rev(t);
}

std::string mode_name(const ControlTable& t) {
    const registry::OperatingMode* m = t.model().mode(static_cast<int>(t.get("operating_mode")));
    return m ? m->name : "position";
}
bool timed(const ControlTable& t) { return (t.get("drive_mode") & kTimeBasedProfileBit) != 0; }

// The fastest the shaft turns: Velocity Limit (44), which bounds Goal Velocity too.
double top_speed(const ControlTable& t) { return ticks_per_s(t, double(t.get("velocity_limit"))); }

// Profile Velocity 0 is "an infinite velocity" (a step): the shaft then goes at its top speed.
double profile_speed(const ControlTable& t, const Shaft& s) {
    if (timed(t)) return s.timed_speed > 0 ? s.timed_speed : top_speed(t);
    const double v = ticks_per_s(t, double(t.get("profile_velocity")));
    return v > 0 ? std::min(v, top_speed(t)) : top_speed(t);
}
// 0 = no ramp (the rectangular profile, or a step).
double profile_accel(const ControlTable& t, const Shaft& s) {
    if (timed(t)) return s.timed_accel;
    return ticks_per_s2(t, double(t.get("profile_acceleration")));
}

// Changes the velocity towards `target` by at most accel * dt (accel 0: at once).
double ramp(double velocity, double target, double accel, double dt) {
    if (accel <= 0) return target;
    const double dv = accel * dt;
    return velocity + std::clamp(target - velocity, -dv, dv);
}

void step_to_position(const ControlTable& t, Shaft& s, double goal, double dt) {
    const double d = goal - s.position;
    const double vmax = profile_speed(t, s), a = profile_accel(t, s);
    // The fastest speed from which the ramp still stops at the goal: v^2 = 2 a d.
    const double reach = a > 0 ? std::sqrt(2 * a * std::abs(d)) : std::abs(d) / dt;
    const double target = std::copysign(std::min(vmax, reach), d);
    s.velocity = ramp(s.velocity, target, a, dt);
    const double next = s.position + s.velocity * dt;
    // Arrived (or would pass the goal within this step): stop on it.
    if ((goal - next) * d <= 0 || std::abs(goal - next) < 1e-6) {
        s.position = goal;
        s.velocity = 0;
        s.profile_ongoing = false;
        return;
    }
    s.position = next;
    s.profile_ongoing = true;
}

// Current and PWM control move an unloaded shaft at the share of its top speed that the goal
// is of its limit: no load model, so the steady state is reached at once.
double free_shaft_speed(const ControlTable& t, const char* goal, const char* limit) {
    const double l = double(t.get(limit));
    return l > 0 ? top_speed(t) * std::clamp(double(t.get(goal)) / l, -1.0, 1.0) : 0;
}

int profile_type(const ControlTable& t, const Shaft& s) {
    if (timed(t)) return s.timed_accel > 0 ? kTrapezoidal : kRectangular;
    if (t.get("profile_velocity") == 0) return 0;
    if (t.get("profile_acceleration") == 0) return kRectangular;
    return s.profile_ongoing && std::abs(s.velocity) < profile_speed(t, s) * 0.999 ? kTriangular : kTrapezoidal;
}

}  // namespace

double ticks_per_rev(const ControlTable& t) { return factor(t, "position_span_ticks", 4096); }

bool position_limits_apply(const ControlTable& table) {
    const registry::OperatingMode* m = table.model().mode(static_cast<int>(table.get("operating_mode")));
    return m ? m->position_limits : true;
}

void plan_timed_profile(const ControlTable& t, Shaft& s) {
    const double span = double(t.get("profile_velocity")) * 1e-3;  // [s]
    const double ramp_s = std::min(double(t.get("profile_acceleration")) * 1e-3, span / 2);
    const double d = std::abs(double(t.get("goal_position")) - s.position);
    if (span <= 0) {
        s.timed_speed = s.timed_accel = 0;
        return;
    }
    // Trapezoid: d = v (span - ramp); the ramps take ramp_s each.
    s.timed_speed = d / (span - ramp_s);
    s.timed_accel = ramp_s > 0 ? s.timed_speed / ramp_s : 0;
}

void step_shaft(ControlTable& t, Shaft& s, double dt) {
    if (dt <= 0) return;
    if (t.get("torque_enable") == 0) {
        s.velocity = 0;
        s.profile_ongoing = false;
    } else {
        const std::string mode = mode_name(t);
        if (mode == "velocity") {
            const double target = ticks_per_s(t, double(t.get("goal_velocity")));
            s.velocity = ramp(s.velocity, target, ticks_per_s2(t, double(t.get("profile_acceleration"))), dt);
            s.position += s.velocity * dt;
        } else if (mode == "current" || mode == "pwm") {
            s.velocity = mode == "current" ? free_shaft_speed(t, "goal_current", "current_limit")
                                           : free_shaft_speed(t, "goal_pwm", "pwm_limit");
            s.position += s.velocity * dt;
        } else {
            step_to_position(t, s, double(t.get("goal_position")), dt);
        }
    }
    publish_shaft(t, s);
}

void publish_shaft(ControlTable& t, const Shaft& s) {
    const int64_t velocity_units = std::llround(s.velocity / ticks_per_s(t, 1.0));
    t.set("present_position", std::llround(s.position));
    t.set("present_velocity", velocity_units);
    t.set("position_trajectory", std::llround(s.position));
    t.set("velocity_trajectory", velocity_units);
    const std::string mode = mode_name(t);
    const bool torque = t.get("torque_enable") != 0;
    t.set("present_current", torque && mode == "current" ? t.get("goal_current") : 0);
    const double share = top_speed(t) > 0 ? s.velocity / top_speed(t) : 0;
    t.set("present_pwm", !torque ? 0 : mode == "pwm" ? t.get("goal_pwm")
                                                    : std::llround(share * double(t.get("pwm_limit"))));
    // Moving (122): |Present Velocity| above Moving Threshold (24) (control_table_moving_2.md).
    t.set("moving", std::llabs(velocity_units) > t.get("moving_threshold") ? 1 : 0);
    const bool positional = mode != "velocity" && mode != "current" && mode != "pwm";
    int status = profile_type(t, s);
    if (s.profile_ongoing) status |= kProfileOngoing;
    if (positional && torque && !s.profile_ongoing && std::llround(s.position) == t.get("goal_position"))
        status |= kInPosition;
    t.set("moving_status", status);
}

}  // namespace arm::sim::dxl2sim
