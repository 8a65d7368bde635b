// smooth_path (timed_path.hpp): a centred moving average as the mean of the linear path over
// each waypoint's window, from running integrals, so that any window costs the same.
#include <algorithm>
#include <cmath>

#include "arm/planning/timed_path.hpp"

namespace arm {

namespace {

// The waypoint k that begins the segment holding t (t_k <= t < t_{k+1}); the last segment's
// k for t at or after the last waypoint.
size_t segment_at(const std::vector<TimedWaypoint>& p, double t) {
    const auto after = std::upper_bound(p.begin(), p.end(), t,
                                        [](double x, const TimedWaypoint& w) { return x < w.t; });
    const auto k = static_cast<size_t>(std::max<std::ptrdiff_t>(0, std::distance(p.begin(), after) - 1));
    return std::min(k, p.size() - 2);
}

// ∫ joint j's path dt [rad·s] from the first waypoint to t, `running` holding it up to each
// waypoint (trapezoids, exact for a linear path).
double integral_to(const std::vector<TimedWaypoint>& p, const std::vector<double>& running, Eigen::Index j,
                   double t) {
    const size_t k = segment_at(p, t);
    const double dt = t - p[k].t;
    const double q_t = p[k].q[j] + (p[k + 1].q[j] - p[k].q[j]) * (dt / (p[k + 1].t - p[k].t));
    return running[k] + 0.5 * (p[k].q[j] + q_t) * dt;
}

}  // namespace

std::vector<TimedWaypoint> smooth_path(const std::vector<TimedWaypoint>& path, double window) {
    std::vector<TimedWaypoint> out = path;
    if (!(window > 0) || path.size() < 3) return out;
    const double first = path.front().t, last = path.back().t;
    std::vector<double> running(path.size());
    // One joint at a time: one running integral in memory, not one per joint.
    for (Eigen::Index j = 0; j < path.front().q.size(); ++j) {
        running[0] = 0;
        for (size_t k = 1; k < path.size(); ++k)
            running[k] = running[k - 1] + 0.5 * (path[k - 1].q[j] + path[k].q[j]) * (path[k].t - path[k - 1].t);
        for (size_t i = 1; i + 1 < path.size(); ++i) {
            const double t = path[i].t;
            const double h = std::min({0.5 * window, t - first, last - t});  // [s] half the window
            if (!(h > 0)) continue;
            out[i].q[j] = (integral_to(path, running, j, t + h) - integral_to(path, running, j, t - h)) / (2 * h);
        }
    }
    return out;
}

}  // namespace arm
