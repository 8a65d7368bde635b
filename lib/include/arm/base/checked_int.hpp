// The one conversion of a double to an integer type (timeouts in ms or ns, raw servo ticks,
// sample and step counts): rounded to the nearest, and refused when the result does not fit.
// A plain static_cast of a NaN or of a value beyond the type's range is undefined behaviour
// (clang's -fsanitize=float-cast-overflow reports it); this cannot overflow.
#pragma once

#include <cmath>
#include <limits>
#include <optional>

namespace arm {

//! `v` rounded to the nearest `Int` (halves away from zero), or nullopt when `v` is NaN or the
//! rounded value lies outside `Int`'s range.
template <class Int>
constexpr std::optional<Int> checked_round(double v) {
    static_assert(std::numeric_limits<Int>::is_integer);
    const double r = std::round(v);
    // Both bounds are powers of two (or zero), so they are exact doubles: [min, max + 1).
    constexpr double lo = static_cast<double>(std::numeric_limits<Int>::min());
    constexpr double hi_excl = 2.0 * static_cast<double>(std::numeric_limits<Int>::max() / 2 + 1);
    if (!(r >= lo && r < hi_excl)) return std::nullopt;  // NaN fails both comparisons
    return static_cast<Int>(r);
}

//! `v` rounded and clamped to [lo, hi]: for a quantity whose extremes mean "as much as the type
//! holds" (a timeout of 1e300 ms waits as long as the clock can count). NaN gives `lo`.
template <class Int>
constexpr Int clamped_round(double v, Int lo, Int hi) {
    if (!(v > static_cast<double>(lo))) return lo;  // NaN and everything at or below lo
    if (!(v < static_cast<double>(hi))) return hi;
    return checked_round<Int>(v).value_or(hi);
}

}  // namespace arm
