// Joint-space trajectories between two configurations: trapezoidal velocity profiles with
// per-joint speed and acceleration limits, synchronised so every joint starts and arrives
// together, or quintic polynomials (zero velocity and acceleration at both ends). Times in
// seconds, angles in radians.
#pragma once

#include <vector>

#include "arm/kinematics/fk.hpp"
#include "arm/model/model.hpp"

namespace arm {

enum class Profile {
    trapezoid,  //!< constant acceleration, cruise, constant deceleration (each joint)
    quintic,    //!< s(τ) = 10τ³ - 15τ⁴ + 6τ⁵: smooth acceleration, zero at the ends
};

struct JointLimits {
    JointVector max_speed;  //!< [rad/s], each > 0, one per joint
    JointVector max_accel;  //!< [rad/s²], each > 0
};

//! The most samples one move may take when it is sampled (arm-traj): 10^6, over five hours at
//! 50 Hz and some 60 MB of records. A longer move is refused, not truncated.
inline constexpr double kMaxSamplesPerMove = 1e6;

//! The model's max_speed and max_accel of each joint.
JointLimits model_limits(const Model& model);

//! One move from `start` to `end` taking `duration` seconds, every joint on the same clock.
struct Segment {
    Profile profile = Profile::trapezoid;
    JointVector start;
    JointVector end;
    double duration = 0;  //!< [s]
    JointVector cruise;   //!< trapezoid: |cruise speed| per joint [rad/s]
    JointVector accel;    //!< trapezoid: |acceleration| per joint [rad/s²]
};

//! Joint positions, velocities and accelerations at one instant.
struct JointState {
    JointVector q;
    JointVector v;
    JointVector a;
};

//! The fastest synchronised move within the limits (start, end and limits of one size, the
//! joint count; a size mismatch is a caller's bug, answered by a zero-length move to `start`), no shorter than `min_duration`, its
//! duration rounded up to a whole number of `quantum` seconds when quantum > 0 (so samples
//! at 1/quantum Hz land exactly on its end). Slower joints keep their acceleration limit and
//! cruise slower so they arrive with the slowest one.
Segment plan_segment(const JointVector& start, const JointVector& end, const JointLimits& limits,
                     Profile profile, double min_duration = 0, double quantum = 0);

//! State at time t [s] since the segment's start (clamped to [0, duration]); exactly `end`
//! at t >= duration.
JointState evaluate(const Segment& segment, double t);

//! Peak |velocity| and |acceleration| each joint reaches in the segment (analytic).
JointState peaks(const Segment& segment);

}  // namespace arm
