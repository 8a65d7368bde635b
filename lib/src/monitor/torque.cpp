#include "arm/monitor/torque.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "arm/monitor/goal_range.hpp"

namespace arm::monitor {

namespace {

// The register `name` of the servo's model, or a refusal naming it (every registry model has
// torque_enable, goal_position and present_position; a model file without one is not armed).
const registry::Register* reg(const setup::Servo& s, const char* name, setup::Outcome& why) {
    const registry::Register* r = s.model ? s.model->find(name) : nullptr;
    if (!r) why = {setup::Status::refused, fmt::format("id {}: its model has no {}", s.id, name)};
    return r;
}

setup::Outcome switch_off(Transport& transport, const setup::Servo& s, const setup::LinkOptions& link) {
    setup::Outcome o;
    const registry::Register* torque = reg(s, "torque_enable", o);
    if (!torque) return o;
    setup::Session session(transport, s, link);
    return session.write(*torque, 0, false);
}

setup::Outcome holdable(Transport& transport, const setup::Servo& s, const setup::LinkOptions& link) {
    setup::Session session(transport, s, link);
    return goal_range(session).outcome;
}

setup::Outcome hold(Transport& transport, const setup::Servo& s, const setup::LinkOptions& link,
                    std::vector<Clamp>& clamped) {
    setup::Outcome o;
    const registry::Register* present = reg(s, "present_position", o);
    const registry::Register* goal = present ? reg(s, "goal_position", o) : nullptr;
    const registry::Register* torque = goal ? reg(s, "torque_enable", o) : nullptr;
    if (!torque) return o;
    setup::Session session(transport, s, link);
    const GoalRange range = goal_range(session);
    // A mode that goal_position does not hold (changed since the start) stays limp; a range that
    // could not be read (a lost reply) still leaves the servo held where it is, unclamped, and the
    // failure reported: limp is worse.
    if (range.outcome.status == setup::Status::refused) return range.outcome;
    int64_t here = 0;
    if (o = session.read(*present, here); !o.ok()) return o;
    const int64_t target = range.outcome.ok() ? std::clamp(here, range.lo, range.hi) : here;
    if (target != here) clamped.push_back({s.id, here, target, range.lo, range.hi, range.bounds});
    if (o = session.write(*goal, target, false); !o.ok()) return o;
    if (o = session.write(*torque, 1, false); !o.ok()) return o;
    return range.outcome;
}

template <class F>
setup::Outcome each(const std::vector<setup::Servo>& servos, F&& f) {
    setup::Outcome first;
    for (const setup::Servo& s : servos) {
        setup::Outcome o = f(s);
        if (!o.ok() && first.ok()) first = std::move(o);
        // A port that failed fails every servo after it: say it once.
        if (first.status == setup::Status::io_error) break;
    }
    return first;
}

}  // namespace

setup::Outcome check_holdable(Transport& transport, const std::vector<setup::Servo>& servos,
                              const setup::LinkOptions& link) {
    return each(servos, [&](const setup::Servo& s) { return holdable(transport, s, link); });
}

setup::Outcome torque_off(Transport& transport, const std::vector<setup::Servo>& servos, const setup::LinkOptions& link) {
    return each(servos, [&](const setup::Servo& s) { return switch_off(transport, s, link); });
}

Held hold_where_they_are(Transport& transport, const std::vector<setup::Servo>& servos, const setup::LinkOptions& link) {
    Held held;
    held.outcome = each(servos, [&](const setup::Servo& s) { return hold(transport, s, link, held.clamped); });
    return held;
}

setup::Outcome start_teaching(Transport& transport, const std::vector<setup::Servo>& servos,
                              const setup::LinkOptions& link, Held& restored) {
    if (setup::Outcome can = check_holdable(transport, servos, link); !can.ok()) return can;
    setup::Outcome off = torque_off(transport, servos, link);
    if (off.ok()) return off;
    off.message = "torque off: " + off.message;
    restored = hold_where_they_are(transport, servos, link);
    return off;
}

}  // namespace arm::monitor
