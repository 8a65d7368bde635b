#include "arm/monitor/goal_range.hpp"

#include <fmt/format.h>

namespace arm::monitor {

namespace {

using registry::Register;
using registry::ServoModel;

// Reads register `name` into `value`; false with `out.outcome` set when it cannot.
bool read_named(setup::Session& session, const char* name, int64_t& value, GoalRange& out) {
    const setup::Servo& s = session.servo();
    const Register* r = s.model->find(name);
    if (!r) {
        out.outcome = {setup::Status::refused, fmt::format("id {}: its model has no {}", s.id, name)};
        return false;
    }
    out.outcome = session.read(*r, value);
    return out.outcome.ok();
}

// The modes of the model whose goal is goal_position, "position (3), extended_position (4)".
std::string position_modes(const ServoModel& m) {
    std::string names;
    for (const registry::OperatingMode& mode : m.operating_modes)
        if (mode.goal == "goal_position") names += fmt::format("{}{} ({})", names.empty() ? "" : ", ", mode.name, mode.value);
    return names;
}

// Protocol 2.0 with operating_mode: a position mode, bounded by the position limits in position mode.
GoalRange by_operating_mode(setup::Session& session, const Register& goal) {
    GoalRange out;
    const setup::Servo& s = session.servo();
    int64_t value = 0;
    if (!read_named(session, "operating_mode", value, out)) return out;
    const registry::OperatingMode* mode = s.model->mode(static_cast<int>(value));
    if (!mode || mode->goal != "goal_position") {
        out.outcome = {setup::Status::refused,
                       fmt::format("id {} is in {} mode (operating_mode {}), where goal_position does not hold it: "
                                   "--teach needs a position mode ({}; arm-servo sets operating_mode)",
                                   s.id, mode ? mode->name : "an unknown", value, position_modes(*s.model))};
        return out;
    }
    if (!mode->position_limits || goal.limit_min.empty() || goal.limit_max.empty()) {
        out.lo = goal.min;
        out.hi = goal.max;
        out.bounds = fmt::format("goal_position's range in {} mode", mode->name);
        return out;
    }
    if (!read_named(session, goal.limit_min.c_str(), out.lo, out) || !read_named(session, goal.limit_max.c_str(), out.hi, out))
        return out;
    out.bounds = goal.limit_min + " ~ " + goal.limit_max;
    return out;
}

// Protocol 1.0 angle limits: wheel, multi-turn or joint mode.
GoalRange by_angle_limits(setup::Session& session) {
    GoalRange out;
    const setup::Servo& s = session.servo();
    if (const auto joint = s.model->joint_control_mode) {
        // XL-320: wheel mode is control_mode's, whatever the angle limits hold.
        int64_t mode = 0;
        if (!read_named(session, "control_mode", mode, out)) return out;
        if (mode != *joint) {
            out.outcome = {setup::Status::refused,
                           fmt::format("id {} is in wheel mode (control_mode {}), where goal_position does not hold "
                                       "it: --teach needs joint mode (control_mode {}; arm-servo sets it)",
                                       s.id, mode, *joint)};
            return out;
        }
    }
    int64_t cw = 0, ccw = 0;
    if (!read_named(session, "cw_angle_limit", cw, out) || !read_named(session, "ccw_angle_limit", ccw, out)) return out;
    if (cw == 0 && ccw == 0) {
        out.outcome = {setup::Status::refused,
                       fmt::format("id {} is in wheel mode (cw_angle_limit and ccw_angle_limit 0), where goal_position "
                                   "does not hold it: --teach needs joint mode (arm-servo sets the angle limits)",
                                   s.id)};
        return out;
    }
    if (const auto& mt = s.model->multi_turn; mt && cw == mt->angle_limits && ccw == mt->angle_limits) {
        out.lo = mt->goal_min;
        out.hi = mt->goal_max;
        out.bounds = "goal_position's range in multi-turn mode";
        return out;
    }
    out.lo = cw;
    out.hi = ccw;
    out.bounds = "cw_angle_limit ~ ccw_angle_limit";
    return out;
}

GoalRange goal_range_read(setup::Session& session) {
    const setup::Servo& s = session.servo();
    const Register* goal = s.model ? s.model->find("goal_position") : nullptr;
    GoalRange out;
    if (!goal) {
        out.outcome = {setup::Status::refused, fmt::format("id {}: its model has no goal_position", s.id)};
        return out;
    }
    if (!s.model->operating_modes.empty()) return by_operating_mode(session, *goal);
    if (s.model->find("cw_angle_limit") && s.model->find("ccw_angle_limit")) return by_angle_limits(session);
    out.lo = goal->min;
    out.hi = goal->max;
    out.bounds = "goal_position's range";
    return out;
}

}  // namespace

GoalRange goal_range(setup::Session& session) {
    GoalRange r = goal_range_read(session);
    // Limits the wrong way round hold no goal (std::clamp would be undefined): refused before
    // any torque goes off.
    if (r.outcome.ok() && r.lo > r.hi)
        r.outcome = {setup::Status::refused,
                     fmt::format("id {}: {} is {} ~ {}, an empty range: --teach cannot hold it within them "
                                 "(arm-servo sets the limits)",
                                 session.servo().id, r.bounds, r.lo, r.hi)};
    return r;
}

}  // namespace arm::monitor
