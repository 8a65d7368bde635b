// A recorded motion replayed with its timing: timed waypoints (arm-record's 'q1 .. qn t=MS')
// kept at their recorded times except where a joint would exceed its speed or acceleration
// limit, where the segments around it are slowed (stretched) just enough; optionally smoothed
// first by a centred moving average. The path is linear between waypoints. Times in seconds,
// angles in radians.
#pragma once

#include <string>
#include <vector>

#include "arm/planning/trajectory.hpp"

namespace arm {

//! One recorded sample: where the joints were at time t.
struct TimedWaypoint {
    double t = 0;  //!< [s], any origin
    JointVector q;  //!< [rad]
};

//! The most waypoints a timed path may hold (arm-traj --keep-times holds a whole recording):
//! 10^6, some 2.8 hours at 100 Hz; each is sizeof(TimedWaypoint) = 80 bytes, and smoothing
//! makes a second copy: arm-traj --keep-times peaks at 125 MB at the cap (220 MB with --smooth).
//! A longer recording is refused.
inline constexpr double kMaxTimedWaypoints = 1e6;

//! The least time between two waypoints [s]: 1 us, the resolution t= is written with (ms with
//! three decimals). Closer waypoints could not be told apart in the output, and a velocity over
//! a span near 0 overflows.
inline constexpr double kMinWaypointSpacing = 1e-6;

//! The most samples one replay may write (streamed, not held): 10^7, over a day at 100 Hz.
inline constexpr double kMaxReplaySamples = 1e7;

struct RetimeOptions {
    //! [s] the width of the centred moving average applied before the limits; 0 = none.
    double smooth_window = 0;
    //! Segment stretches the local acceleration repair may make before it gives up and
    //! stretches every segment by one factor instead (which always succeeds): per waypoint.
    double local_stretches_per_waypoint = 64;
};

struct RetimeResult {
    //! The path: the same positions (smoothed when asked), the first waypoint's time kept and
    //! every later time shifted by the time added before it.
    std::vector<TimedWaypoint> path;
    long stretched_segments = 0;  //!< segments that take longer than recorded
    long segments = 0;            //!< waypoints - 1
    double added_time = 0;        //!< [s] the total time the stretches added
    bool uniform_stretch = false; //!< the local repair gave up and every segment was stretched
    std::string error;            //!< non-empty: the input was not a path (nothing retimed)
    bool ok() const { return error.empty(); }
};

//! Why `path` is not a timed path for `limits`: a waypoint of another joint count, a
//! non-finite value, times not increasing by at least kMinWaypointSpacing, a limit not > 0.
//! Empty when it is.
std::string timed_path_error(const std::vector<TimedWaypoint>& path, const JointLimits& limits);

//! Each waypoint's position replaced by the mean of the path (linear between waypoints) over
//! [t - h, t + h], h = min(window/2, t - t_first, t_last - t): the window narrows near the ends
//! so that it stays centred, and the first and last waypoints are kept. A constant path stays
//! constant, a ramp (q linear in t) stays the same ramp. Times unchanged; window <= 0: a copy.
std::vector<TimedWaypoint> smooth_path(const std::vector<TimedWaypoint>& path, double window);

//! The path smoothed (options.smooth_window), then retimed within `limits`: a segment on which a
//! joint would move faster than its max_speed takes exactly as long as that joint needs at it;
//! then at every waypoint the change of velocity between the segments around it, over their mean
//! duration, stays within each joint's max_accel (the arm is still before the first waypoint
//! and after the last: it comes from rest and stops there, the segment beside counting twice),
//! the two segments around a waypoint over its limit stretched by the square root of the
//! excess (so that its acceleration is the limit) until none is over. Segments within the
//! limits keep their recorded durations exactly.
//! `path` is taken by value: a caller done with it moves it in, and without smoothing no copy
//! is made.
RetimeResult retime_path(std::vector<TimedWaypoint> path, const JointLimits& limits,
                         const RetimeOptions& options = {});

//! The path at time t [s]: q linear between the waypoints around t, v the velocity of that
//! segment, a the change of velocity at the waypoint that begins it over the mean duration of
//! the segments around that waypoint (the quantity retime_path bounds). Before the first
//! waypoint and from the last on: that waypoint, v = a = 0. An empty path: empty vectors.
JointState sample_path(const std::vector<TimedWaypoint>& path, double t);

}  // namespace arm
