#include "arm/planning/timed_path.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include <fmt/format.h>

namespace arm {

namespace {

// A stretch factor a hair above what the limit needs, so that rounding leaves the repaired
// acceleration at the limit or below it, never 1 ulp above.
constexpr double kStretchMargin = 1 + 1e-12;

// The segments' durations [s] while they are retimed; segment k runs from waypoint k to k + 1.
struct Durations {
    const std::vector<TimedWaypoint>& path;
    std::vector<double> d;

    long segments() const { return static_cast<long>(d.size()); }
    JointVector velocity(long k) const {  // [rad/s]; rest outside the path
        if (k < 0 || k >= segments()) return JointVector::Zero(path.front().q.size());
        const auto i = static_cast<size_t>(k);
        return (path[i + 1].q - path[i].q) / d[i];
    }
    // The mean duration of the segments around waypoint i; an end's one segment counts twice
    // (the arm held still for as long before the first waypoint and after the last).
    double mean_duration(long i) const {
        const bool before = i > 0, after = i < segments();
        if (before && after) return 0.5 * (d[static_cast<size_t>(i - 1)] + d[static_cast<size_t>(i)]);
        return before ? d[static_cast<size_t>(i - 1)] : d[static_cast<size_t>(i)];
    }
    // Waypoint i's largest |acceleration| / max_accel over the joints: over the limit when > 1.
    double accel_ratio(long i, const JointLimits& limits) const {
        const JointVector dv = velocity(i) - velocity(i - 1);
        return (dv.cwiseAbs().array() / limits.max_accel.array()).maxCoeff() / mean_duration(i);
    }
    void stretch_around(long i, double factor) {
        if (i > 0) d[static_cast<size_t>(i - 1)] *= factor;
        if (i < segments()) d[static_cast<size_t>(i)] *= factor;
    }
};

// Every segment at least as long as its fastest joint needs at max_speed.
void stretch_to_speed(Durations& s, const JointLimits& limits) {
    for (long k = 0; k < s.segments(); ++k) {
        const auto i = static_cast<size_t>(k);
        const JointVector dq = (s.path[i + 1].q - s.path[i].q).cwiseAbs();
        const double need = (dq.array() / limits.max_speed.array()).maxCoeff();  // [s]
        if (need > s.d[i]) s.d[i] = need;
    }
}

// Repairs each waypoint over the acceleration limit and then looks at its neighbours again,
// whose velocities the repair changed; false when `budget` stretches did not suffice.
bool repair_accel_locally(Durations& s, const JointLimits& limits, double budget) {
    const long waypoints = s.segments() + 1;
    std::deque<long> todo;
    std::vector<char> queued(static_cast<size_t>(waypoints), 1);
    for (long i = 0; i < waypoints; ++i) todo.push_back(i);
    double stretches = 0;
    while (!todo.empty()) {
        const long i = todo.front();
        todo.pop_front();
        queued[static_cast<size_t>(i)] = 0;
        const double r = s.accel_ratio(i, limits);
        if (!(r > 1)) continue;
        if (++stretches > budget) return false;
        // Both segments times f: the velocities / f, the mean duration * f, the ratio / f².
        s.stretch_around(i, std::sqrt(r) * kStretchMargin);
        for (long n : {i - 1, i + 1})
            if (n >= 0 && n < waypoints && !queued[static_cast<size_t>(n)]) {
                queued[static_cast<size_t>(n)] = 1;
                todo.push_back(n);
            }
    }
    return true;
}

// Every segment times one factor: every acceleration / factor², so the worst one reaches the limit.
void stretch_uniformly(Durations& s, const JointLimits& limits) {
    double worst = 0;
    for (long i = 0; i <= s.segments(); ++i) worst = std::max(worst, s.accel_ratio(i, limits));
    if (!(worst > 1)) return;
    const double f = std::sqrt(worst) * kStretchMargin;
    for (double& d : s.d) d *= f;
}

}  // namespace

std::string timed_path_error(const std::vector<TimedWaypoint>& path, const JointLimits& limits) {
    const Eigen::Index n = limits.max_speed.size();
    if (limits.max_accel.size() != n) return "the speed and acceleration limits differ in size";
    if (!(limits.max_speed.array() > 0).all() || !(limits.max_accel.array() > 0).all() ||
        !limits.max_speed.allFinite() || !limits.max_accel.allFinite())
        return "a joint limit is not a positive number";
    for (size_t k = 0; k < path.size(); ++k) {
        const TimedWaypoint& w = path[k];
        if (w.q.size() != n) return fmt::format("waypoint {} has {} joints, not {}", k + 1, w.q.size(), n);
        if (!std::isfinite(w.t) || !w.q.allFinite()) return fmt::format("waypoint {} is not finite", k + 1);
        if (k > 0 && !(w.t - path[k - 1].t >= kMinWaypointSpacing))
            return fmt::format("waypoint {}'s time is not at least {:g} s after the one before", k + 1,
                               kMinWaypointSpacing);
    }
    return {};
}

RetimeResult retime_path(std::vector<TimedWaypoint> path, const JointLimits& limits,
                         const RetimeOptions& options) {
    RetimeResult r;
    r.error = timed_path_error(path, limits);
    if (!r.ok()) return r;
    r.path = options.smooth_window > 0 ? smooth_path(path, options.smooth_window) : std::move(path);
    if (r.path.size() < 2) return r;
    Durations s{r.path, {}};
    s.d.reserve(r.path.size() - 1);
    for (size_t k = 0; k + 1 < r.path.size(); ++k) s.d.push_back(r.path[k + 1].t - r.path[k].t);
    const std::vector<double> recorded = s.d;
    stretch_to_speed(s, limits);
    const double budget = options.local_stretches_per_waypoint * static_cast<double>(r.path.size());
    if (!repair_accel_locally(s, limits, budget)) {
        r.uniform_stretch = true;
        stretch_uniformly(s, limits);
    }
    // Shift each time by what was added before it; an untouched path keeps its times exactly.
    double shift = 0;
    r.segments = s.segments();
    for (size_t k = 0; k < recorded.size(); ++k) {
        const double added = s.d[k] - recorded[k];
        if (added > 0) {
            ++r.stretched_segments;
            r.added_time += added;
            shift += added;
        }
        r.path[k + 1].t += shift;
    }
    return r;
}

JointState sample_path(const std::vector<TimedWaypoint>& path, double t) {
    JointState st;
    if (path.empty()) return st;
    const Eigen::Index n = path.front().q.size();
    st.v = JointVector::Zero(n);
    st.a = JointVector::Zero(n);
    if (!(t > path.front().t)) {
        st.q = path.front().q;
        return st;
    }
    if (t >= path.back().t) {
        st.q = path.back().q;
        return st;
    }
    // The segment [t_k, t_{k+1}) holding t, and the one before it (rest before the first).
    const auto after = std::upper_bound(path.begin(), path.end(), t,
                                        [](double x, const TimedWaypoint& w) { return x < w.t; });
    const auto k = static_cast<size_t>(std::distance(path.begin(), after) - 1);
    const double d = path[k + 1].t - path[k].t;  // [s]
    const JointVector v = (path[k + 1].q - path[k].q) / d;
    JointVector v_before = JointVector::Zero(n);
    double mean = d;  // the first waypoint's segment counts twice (retime_path)
    if (k > 0) {
        const double d_before = path[k].t - path[k - 1].t;
        v_before = (path[k].q - path[k - 1].q) / d_before;
        mean = 0.5 * (d_before + d);
    }
    st.q = path[k].q + (path[k + 1].q - path[k].q) * ((t - path[k].t) / d);
    st.v = v;
    st.a = (v - v_before) / mean;
    return st;
}

}  // namespace arm
