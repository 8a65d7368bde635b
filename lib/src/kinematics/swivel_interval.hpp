// Interval arithmetic over a swivel interval, for position IK's proof that a part of the family
// holds at most one minimum of the distance (ik.cpp, search_piece): enclosures of sinusoids
// c0 + c1 cos ψ + c2 sin ψ and of their derivative over ψ in [x, y], and the four operations on
// intervals. Internal to the library.
//
// The enclosures are exact in real arithmetic; in floating point each end is off by a few ulps
// of the largest term, which matters only where the quantity bounded is itself at rounding level
// (there the search ends at the floor part width either way).
#pragma once

#include <algorithm>
#include <cmath>

#include "kinematics/fast_trig.hpp"

namespace arm::swivel {

struct Interval {
    double lo, hi;
};

inline Interval hull(double a, double b) { return a <= b ? Interval{a, b} : Interval{b, a}; }
inline Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Interval operator-(Interval a, Interval b) { return {a.lo - b.hi, a.hi - b.lo}; }
inline Interval operator-(Interval a) { return {-a.hi, -a.lo}; }
inline Interval operator-(double k, Interval a) { return {k - a.hi, k - a.lo}; }
inline Interval operator*(double k, Interval a) { return k >= 0 ? Interval{k * a.lo, k * a.hi} : Interval{k * a.hi, k * a.lo}; }
inline Interval operator*(Interval a, Interval b) {
    const double p = a.lo * b.lo, q = a.lo * b.hi, r = a.hi * b.lo, s = a.hi * b.hi;
    return {std::min(std::min(p, q), std::min(r, s)), std::max(std::max(p, q), std::max(r, s))};
}
inline Interval square(Interval a) {
    if (a.lo >= 0) return {a.lo * a.lo, a.hi * a.hi};
    if (a.hi <= 0) return {a.hi * a.hi, a.lo * a.lo};
    return {0, std::max(a.lo * a.lo, a.hi * a.hi)};
}
//! 1 / a for a > 0 throughout (the callers test a.lo > 0 first).
inline Interval reciprocal(Interval a) { return {1 / a.hi, 1 / a.lo}; }
//! √a for a >= 0 throughout.
inline Interval sqrt_of(Interval a) { return {std::sqrt(a.lo), std::sqrt(a.hi)}; }

//! ψ in [x, y] as m + t, |t| <= h, with m the middle: (cos m, sin m) and the bounds
//! cos t >= 1 - h²/2 and |sin t| <= h (both hold for every t; at most ±1).
struct Span {
    double cm, sm;  // cos m, sin m
    double ch, sh;  // lower bound of cos t, upper bound of |sin t|
};
inline Span span_of(double x, double y) {
    Span sp;
    const double h = 0.5 * (y - x);
    fast::sincos(x + h, sp.sm, sp.cm);
    sp.ch = std::max(-1.0, 1 - 0.5 * h * h);
    sp.sh = std::min(1.0, h);
    return sp;
}

//! A sinusoid's value and derivative over a span.
struct Enclosure {
    Interval value, rate;
};

//! f = c0 + c1 cos ψ + c2 sin ψ over a span: with A = f(m) - c0 and B = f'(m),
//! f(m + t) = c0 + A cos t + B sin t and f'(m + t) = B cos t - A sin t.
template <class Sinusoid>
Enclosure enclose(const Sinusoid& f, const Span& sp) {
    const double A = f.c1 * sp.cm + f.c2 * sp.sm, B = f.c2 * sp.cm - f.c1 * sp.sm;
    const Interval a = hull(A * sp.ch, A), b = hull(B * sp.ch, B);
    const double across_a = std::abs(A) * sp.sh, across_b = std::abs(B) * sp.sh;
    return {{f.c0 + a.lo - across_b, f.c0 + a.hi + across_b}, {b.lo - across_a, b.hi + across_a}};
}

}  // namespace arm::swivel
