// sincos and atan2 for the kinematics' hot paths, accurate to a few ulps (checked against libm in
// tests/unit/kinematics_test.cpp), inlined and branch-light: FK and the IK search call them
// millions of times a second. Internal to the library.
#pragma once

#include <cmath>
#include <cstdint>

namespace arm::fast {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoOverPi = 0.6366197723675814;
inline constexpr double kInfinity = __builtin_inf();
//! π/2 in three parts for Cody-Waite reduction: 30 + 30 bits + the rest, so n·part is exact for
//! the first two (|n| < 2^23).
inline constexpr double kPiOver2[3] = {1.5707963276654482, -8.705515692000731e-10, -3.50343439808993e-19};
//! atan2's reduction: tan(kπ/24), k = 0..6 (the last is 1 rounded down), and the midpoints
//! tan((2k+1)π/48) between them.
inline constexpr double kTanK[7] = {0.0, 0.13165249758739583, 0.2679491924311227, 0.41421356237309503,
                                    0.5773502691896257, 0.7673269879789604, 0.9999999999999999};
inline constexpr double kTanMid[6] = {0.06554346281523822, 0.198912367379658, 0.3394542588633758,
                                      0.49314542603130407, 0.6681786379192989, 0.8769764629927568};

//! x rounded to the nearest integer (halves away from zero), for |x| < 2^62: a conversion
//! instruction, where std::nearbyint is a library call on baseline x86-64. NaN and |x| >= 2^62
//! give 0 (converting them is undefined behaviour); sincos of such an x is then NaN or
//! meaningless either way, and the tools keep their angles within ±3600 (docs/cli.md "Numbers").
inline double round_int(double x) {
    constexpr double kLimit = 4611686018427387904.0;  // 2^62
    const double t = x > -kLimit && x < kLimit ? x : 0.0;
    return static_cast<double>(static_cast<long long>(t + (t >= 0 ? 0.5 : -0.5)));
}

//! sin r and cos r for |r| <= π/4, in double or over vector lanes: r + r z S(z) and
//! 1 - z/2 + z² C(z), z = r², with S and C of degree 5. Their coefficients are the Chebyshev fit
//! of (sin r / r - 1) / z and (cos r - 1 + z/2) / z² on [0, (π/4)²] (scripts/fit-trig-coefficients,
//! mpmath): within 2e-17 and 1.3e-18 of those functions; evaluated in double, within 1.2e-16.
//! Estrin's scheme (pairs, then powers of z) keeps the dependency chains short.
template <class T>
inline __attribute__((always_inline)) void sincos_kernel(const T& r, T& sr, T& cr) {
    constexpr double S0 = -0.16666666666666666, S1 = 0.008333333333330948,
                     S2 = -0.00019841269836758574, S3 = 2.755731610255244e-06,
                     S4 = -2.5051131845003624e-08, S5 = 1.5918129294866608e-10;
    constexpr double C0 = 0.041666666666666664, C1 = -0.0013888888888887398,
                     C2 = 2.480158729876569e-05, C3 = -2.7557317271729793e-07,
                     C4 = 2.08761462684032e-09, C5 = -1.1382632425521717e-11;
    const T z = r * r, z2 = z * z, z4 = z2 * z2;
    const T ps = (S0 + S1 * z) + z2 * (S2 + S3 * z) + z4 * (S4 + S5 * z);
    const T pc = (C0 + C1 * z) + z2 * (C2 + C3 * z) + z4 * (C4 + C5 * z);
    sr = r + (r * z) * ps;
    cr = (1 - 0.5 * z) + z2 * pc;
}

//! sin and cos of x (|x| up to ~1e6 rad; joint angles are within ±4π). Cody-Waite reduction by
//! π/2 in three parts (30 + 30 bits + rest, so n·P1 and n·P2 are exact), then sincos_kernel.
inline void sincos(double x, double& s, double& c) {
    const double n = round_int(x * kTwoOverPi);
    const double r = ((x - n * kPiOver2[0]) - n * kPiOver2[1]) - n * kPiOver2[2];
    double sr, cr;
    sincos_kernel(r, sr, cr);
    switch (static_cast<long long>(n) & 3) {
        case 0: s = sr, c = cr; break;
        case 1: s = cr, c = -sr; break;
        case 2: s = -sr, c = -cr; break;
        default: s = -cr, c = sr; break;
    }
}

//! atan2(y, x) to within a few ulps. Reduces y/x to [0, 1], then to |u| <= tan(π/48) about the
//! nearest tan(kπ/24), k = 0..6, where six Taylor terms of atan leave less than 3e-17.
inline double atan2(double y, double x) {
    const double ax = std::abs(x), ay = std::abs(y);
    const bool swap = ay > ax;
    const double num = swap ? ax : ay, den = swap ? ay : ax;
    if (!(den > 0)) return std::atan2(y, x);  // both zero, or NaN
    const double t = num / den;
    const int k = (t > kTanMid[0]) + (t > kTanMid[1]) + (t > kTanMid[2]) + (t > kTanMid[3]) +
                  (t > kTanMid[4]) + (t > kTanMid[5]);
    const double tk = kTanK[k];
    const double u = (t - tk) / (1 + t * tk), u2 = u * u;
    double a = u * (1 + u2 * (-1.0 / 3 + u2 * (1.0 / 5 + u2 * (-1.0 / 7 + u2 * (1.0 / 9 + u2 * (-1.0 / 11))))));
    a += k * (kPi / 24);
    if (swap) a = kPi / 2 - a;
    if (std::signbit(x)) a = kPi - a;
    return std::signbit(y) ? -a : a;
}

// ---------------------------------------------------------------------------------------------
// The same two functions over several angles at once, in GCC vector types: FK needs five sincos
// and pose IK five atan2 whose arguments are all known before the first is needed, so one pass
// over lanes replaces five dependent calls, and there is no branch on the quadrant or the sector
// to mispredict. The code is portable (the compiler lowers a vector to SSE2 pairs on baseline
// x86-64, to AVX registers where the function is compiled for them); lane results equal the
// scalar functions' to within their stated accuracy (tested in tests/unit/kinematics_test.cpp).

// The functions take and give vectors by reference: GCC warns (-Wpsabi) that vectors passed by
// value have another ABI where AVX is enabled, even for calls that are always inlined.

using Vec4 = double __attribute__((vector_size(32)));
using Mask4 = std::int64_t __attribute__((vector_size(32)));
using Vec8 = double __attribute__((vector_size(64)));
using Mask8 = std::int64_t __attribute__((vector_size(64)));

template <class V>
struct MaskOf;
template <>
struct MaskOf<Vec4> {
    using type = Mask4;
};
template <>
struct MaskOf<Vec8> {
    using type = Mask8;
};

//! Lane-wise nearest integer (ties to even), for |x| < 2^51: adding and removing 1.5·2^52 leaves
//! no fraction bits.
template <class V>
inline __attribute__((always_inline)) void round_lanes(const V& x, V& out) {
    constexpr double kShift = 6755399441055744.0;
    out = (x + kShift) - kShift;
}

//! Lane-wise sin and cos; the method of the scalar sincos, with the quadrant applied by bit
//! operations. |x| up to ~1e6 rad, as the scalar sincos (the three-part reduction).
template <class V>
inline __attribute__((always_inline)) void sincos_lanes(const V& x, V& s, V& c) {
    using M = typename MaskOf<V>::type;
    // Adding 1.5·2^52 rounds x·2/π to an integer and leaves it, two's complement, in the low
    // bits of the mantissa: the quadrant without a conversion instruction.
    constexpr double kShift = 6755399441055744.0;
    const V shifted = x * kTwoOverPi + kShift;
    const V n = shifted - kShift;
    const M quadrant = __builtin_bit_cast(M, shifted);
    const V r = ((x - n * kPiOver2[0]) - n * kPiOver2[1]) - n * kPiOver2[2];
    V sr, cr;
    sincos_kernel(r, sr, cr);
    // Quadrant n: odd swaps sin and cos; sin is negated when bit 1 of n is set, cos when bit 1
    // of n + 1 is.
    const M odd = -(quadrant & 1);
    const M sr_bits = __builtin_bit_cast(M, sr), cr_bits = __builtin_bit_cast(M, cr);
    const M s_bits = ((odd & cr_bits) | (~odd & sr_bits)) ^ ((quadrant & 2) << 62);
    const M c_bits = ((odd & sr_bits) | (~odd & cr_bits)) ^ (((quadrant + 1) & 2) << 62);
    s = __builtin_bit_cast(V, s_bits);
    c = __builtin_bit_cast(V, c_bits);
}

//! Lane-wise atan2(y, x), the method of the scalar atan2 with one division: the sector test
//! t > m becomes num > m·den, and u = (t - tk) / (1 + t·tk) = (num - tk·den) / (den + tk·num).
//! Lanes where x and y are both zero, either is infinite or NaN are finished by std::atan2, so
//! signed zeros, the axes and infinities come out as libm's.
template <class V>
inline __attribute__((always_inline)) void atan2_lanes(const V& y, const V& x, V& out) {
    using M = typename MaskOf<V>::type;
    constexpr int kLanes = sizeof(V) / sizeof(double);
    constexpr std::int64_t kSign = INT64_MIN;
    const M x_bits = __builtin_bit_cast(M, x), y_bits = __builtin_bit_cast(M, y);
    const M ax_bits = x_bits & ~kSign, ay_bits = y_bits & ~kSign;
    const V ax = __builtin_bit_cast(V, ax_bits), ay = __builtin_bit_cast(V, ay_bits);
    const M swap = ay > ax;
    const V num = swap ? ax : ay, den = swap ? ay : ax;
    V tk = num * 0, base = num * 0;
    for (int k = 0; k < 6; ++k) {
        const M beyond = num > kTanMid[k] * den;  // masks grow monotonically with k
        tk = beyond ? V{} + kTanK[k + 1] : tk;
        base = beyond ? V{} + (k + 1) * (kPi / 24) : base;
    }
    const V u = (num - tk * den) / (den + tk * num), u2 = u * u;
    V a = u * (1 + u2 * (-1.0 / 3 +
                         u2 * (1.0 / 5 + u2 * (-1.0 / 7 + u2 * (1.0 / 9 + u2 * (-1.0 / 11))))));
    a += base;
    a = swap ? kPi / 2 - a : a;
    a = (x_bits < 0) ? kPi - a : a;  // the sign bit of x, so -0 counts as negative, as in libm
    const M a_bits = __builtin_bit_cast(M, a) ^ (y_bits & kSign);
    out = __builtin_bit_cast(V, a_bits);
    const M degenerate = ~((den > 0) & (den < kInfinity));  // zeros, NaN, or an infinite argument
    for (int i = 0; i < kLanes; ++i)
        if (degenerate[i]) out[i] = std::atan2(y[i], x[i]);
}

}  // namespace arm::fast
