// The ranges of the numbers records hold (docs/cli.md "Numbers"): every tool that reads a
// record checks its numbers against these, so one bound holds for every tool.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "arm/base/number_range.hpp"

namespace arm::records {

//! The largest angle a record or option holds, in its unit (deg, or rad with --rad): ten turns
//! either way in degrees, beyond any joint's travel; 3600 keeps sine and cosine exact in
//! either unit (at 1e308 they are NaN).
inline constexpr double kMaxAngle = 3600;
inline constexpr NumberRange kAngleDeg{-kMaxAngle, kMaxAngle, "deg"};
inline constexpr NumberRange kAngleRad{-kMaxAngle, kMaxAngle, "rad"};
//! An angle option of a tool that takes --rad (parsed before the unit is known).
inline constexpr NumberRange kAngleOption{-kMaxAngle, kMaxAngle, "deg (rad with --rad)"};
//! A coordinate [mm]: a kilometre either way, a thousand times any arm's reach; its square and
//! sums of squares stay far from overflow.
inline constexpr NumberRange kLengthMm{-1e6, 1e6, "mm"};
//! A direction or rotation component (no unit; approach vectors of any length are normalised).
inline constexpr NumberRange kComponent{-1e6, 1e6, {}};
//! A speed= option [deg/s, or rad/s with --rad]; 0 means the device's own top speed.
inline constexpr NumberRange kSpeedDegS{0, 1e6, "deg/s"};
inline constexpr NumberRange kSpeedRadS{0, 1e6, "rad/s"};
//! A t= timestamp [ms]: up to about 31 years.
inline constexpr NumberRange kTimeMs{0, 1e12, "ms"};

//! The angle range of a record in degrees, or in radians when `rad`.
constexpr const NumberRange& angle_range(bool rad) { return rad ? kAngleRad : kAngleDeg; }

//! Why the numbers `values` of a record are not acceptable: nullopt when each value lies in
//! `range`, else the first one outside as "value N: V is outside RANGE" (N counts from 1).
std::optional<std::string> values_outside(std::span<const double> values, const NumberRange& range);

}  // namespace arm::records
