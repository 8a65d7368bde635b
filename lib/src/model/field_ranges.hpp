// The range of every number of a model file and a calibration file (docs/cli.md "Numbers"):
// what is physically sane for a 5-DOF arm, wide enough for any real one, narrow enough that
// nothing computed from it overflows or divides by (almost) zero later. The readers check each
// field against its range and name the file, line and field of one outside it.
#pragma once

#include "arm/base/number_range.hpp"

namespace arm::field_range {

// ---- geometry
inline constexpr NumberRange kAngleDeg{-360, 360, "deg"};     //!< DH twists, offsets, limits
inline constexpr NumberRange kLinkMm{-1e5, 1e5, "mm"};        //!< DH a and d: up to 100 m
inline constexpr NumberRange kPositionMm{-1e6, 1e6, "mm"};    //!< calibration points, boxes
inline constexpr NumberRange kComponent{-1e6, 1e6, {}};       //!< rotation and normal entries

// ---- motion limits: below the lower ends a move of a few degrees takes hours of samples
inline constexpr NumberRange kMaxSpeedDegS{0.01, 1e5, "deg/s"};
inline constexpr NumberRange kMaxAccelDegS2{0.01, 1e7, "deg/s^2"};
// ---- a prismatic joint's travel and motion limits, as kLinkMm and the angular ones above
inline constexpr NumberRange kTravelMm{-1e5, 1e5, "mm"};
inline constexpr NumberRange kMaxSpeedMmS{0.01, 1e6, "mm/s"};
inline constexpr NumberRange kMaxAccelMmS2{0.01, 1e8, "mm/s^2"};

// ---- actuators: raw units are a device's integers (RX-64: 0..1023, DC: 0..720)
inline constexpr NumberRange kUnitsPerDegree = above(0, 1e6, "raw units/deg");
inline constexpr NumberRange kRawUnits{-1e9, 1e9, "raw units"};
inline constexpr NumberRange kSpeedUnitsPerDegS = above(0, 1e6, "raw units per deg/s");
inline constexpr NumberRange kSpeedRawMax{1, 1e6, "raw units"};
inline constexpr NumberRange kDeviceId{0, 253, {}};           //!< Dynamixel 0..253, DC 1..12
inline constexpr NumberRange kDirection{-1, 1, {}};           //!< +1 or -1 (checked apart)

// ---- drive trains (Table 2.3): Faulhaber motors run up to some 10^4 rpm, gearheads up to a
// few thousand to one; an encoder with no lines counts nothing. The DC controller's firmware
// holds rpm, gear ratio and lines as 16-bit integers (fw_config_default), hence 1..65535.
inline constexpr NumberRange kNoLoadRpm{1, 65535, "rpm"};
inline constexpr NumberRange kStallTorqueMnm{0, 1e6, "mNm"};
inline constexpr NumberRange kGearRatio{1, 65535, {}};        //!< motor turns per joint turn
inline constexpr NumberRange kEncoderCpr{1, 65535, "cycles/rev"};

// ---- the model as a whole
inline constexpr NumberRange kArmId{0, 2, {}};                //!< 0 Dynamixel, 1 right, 2 left
inline constexpr NumberRange kBaud{300, 4e6, "bit/s"};
inline constexpr NumberRange kReturnDelayUs{0, 1e6, "us"};

}  // namespace arm::field_range
