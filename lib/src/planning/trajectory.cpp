#include "arm/planning/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace arm {

namespace {

// Quintic s(τ) = 10τ³ - 15τ⁴ + 6τ⁵: peak ds/dτ = 15/8 at τ = 1/2, peak |d²s/dτ²| = 10/√3 at
// τ = (3 ∓ √3)/6.
constexpr double kQuinticPeakSpeed = 15.0 / 8.0;
const double kQuinticPeakAccel = 10.0 / std::sqrt(3.0);

// Shortest time for one joint to travel `dist` ≥ 0 with a trapezoid (or triangle) profile.
double trapezoid_min_time(double dist, double vmax, double amax) {
    if (dist <= 0) return 0;
    if (dist >= vmax * vmax / amax) return dist / vmax + vmax / amax;
    return 2.0 * std::sqrt(dist / amax);
}

double quintic_min_time(double dist, double vmax, double amax) {
    if (dist <= 0) return 0;
    return std::max(kQuinticPeakSpeed * dist / vmax, std::sqrt(kQuinticPeakAccel * dist / amax));
}

}  // namespace

JointLimits model_limits(const Model& model) {
    JointLimits l;
    const int n = joint_count(model);
    l.max_speed.resize(n);
    l.max_accel.resize(n);
    for (int i = 0; i < n; ++i) {
        l.max_speed[i] = model.joints[static_cast<size_t>(i)].max_speed;
        l.max_accel[i] = model.joints[static_cast<size_t>(i)].max_accel;
    }
    return l;
}

Segment plan_segment(const JointVector& start, const JointVector& end, const JointLimits& limits,
                     Profile profile, double min_duration, double quantum) {
    Segment s;
    s.profile = profile;
    s.start = start;
    const Eigen::Index n = start.size();
    s.cruise = JointVector::Zero(n);
    s.accel = JointVector::Zero(n);
    if (end.size() != n || limits.max_speed.size() != n || limits.max_accel.size() != n) {
        s.end = start;
        return s;
    }
    s.end = end;
    double T = std::max(0.0, min_duration);
    for (Eigen::Index i = 0; i < n; ++i) {
        double d = std::abs(end[i] - start[i]);
        T = std::max(T, profile == Profile::trapezoid
                            ? trapezoid_min_time(d, limits.max_speed[i], limits.max_accel[i])
                            : quintic_min_time(d, limits.max_speed[i], limits.max_accel[i]));
    }
    if (quantum > 0 && T > 0) {
        // Round up, but not by a whole quantum for a value that is already a multiple.
        double k = std::ceil(T / quantum - 1e-9);
        T = k * quantum;
    }
    s.duration = T;
    if (profile == Profile::trapezoid && T > 0) {
        for (Eigen::Index i = 0; i < n; ++i) {
            double d = std::abs(end[i] - start[i]);
            double a = limits.max_accel[i];
            if (d <= 0) continue;
            // Cruise speed v for duration T at acceleration a: d = v (T - v/a), the smaller root
            // of v² - aTv + ad = 0. T ≥ the joint's own shortest time keeps it real and ≤ vmax.
            double disc = std::max(0.0, a * a * T * T - 4.0 * a * d);
            double v = (a * T - std::sqrt(disc)) / 2.0;
            s.cruise[i] = v;
            s.accel[i] = a;
        }
    }
    return s;
}

JointState evaluate(const Segment& s, double t) {
    const Eigen::Index n = s.start.size();
    JointState st;
    st.q = JointVector::Zero(n);
    st.v = JointVector::Zero(n);
    st.a = JointVector::Zero(n);
    if (t >= s.duration || s.duration <= 0) {
        st.q = s.end;
        return st;
    }
    if (t <= 0) {
        st.q = s.start;
        if (s.profile == Profile::trapezoid) st.a = s.accel.cwiseProduct((s.end - s.start).cwiseSign());
        return st;
    }
    const double T = s.duration;
    for (Eigen::Index i = 0; i < n; ++i) {
        const double delta = s.end[i] - s.start[i];
        const double sign = delta < 0 ? -1.0 : 1.0;
        const double d = std::abs(delta);
        double pos = 0, vel = 0, acc = 0;
        if (d > 0) {
            if (s.profile == Profile::quintic) {
                double u = t / T;
                pos = d * u * u * u * (10 - 15 * u + 6 * u * u);
                vel = d / T * 30 * u * u * (1 - 2 * u + u * u);
                acc = d / (T * T) * 60 * u * (1 - 3 * u + 2 * u * u);
            } else {
                const double v = s.cruise[i], a = s.accel[i];
                const double ta = v / a;
                if (t < ta) {
                    pos = 0.5 * a * t * t;
                    vel = a * t;
                    acc = a;
                } else if (t <= T - ta) {
                    pos = 0.5 * a * ta * ta + v * (t - ta);
                    vel = v;
                } else {
                    double r = T - t;
                    pos = d - 0.5 * a * r * r;
                    vel = a * r;
                    acc = -a;
                }
            }
        }
        st.q[i] = s.start[i] + sign * pos;
        st.v[i] = sign * vel;
        st.a[i] = sign * acc;
    }
    return st;
}

JointState peaks(const Segment& s) {
    const Eigen::Index n = s.start.size();
    JointState p;
    p.q = s.end;
    p.v = JointVector::Zero(n);
    p.a = JointVector::Zero(n);
    if (s.duration <= 0) return p;
    for (Eigen::Index i = 0; i < n; ++i) {
        double d = std::abs(s.end[i] - s.start[i]);
        if (s.profile == Profile::quintic) {
            p.v[i] = kQuinticPeakSpeed * d / s.duration;
            p.a[i] = kQuinticPeakAccel * d / (s.duration * s.duration);
        } else {
            p.v[i] = s.cruise[i];
            p.a[i] = d > 0 ? s.accel[i] : 0;
        }
    }
    return p;
}

}  // namespace arm
