// lnss/core/units.hpp — every conversion factor of the toolkit, in one place.
//
// Conventions: SI inside (m, s, rad, W, Hz). Values are converted only at the edges (scene
// files, CLI, reports) with the factors below; no inline `*1e3` anywhere else.
//
//   double range_m = 385000.0 * units::kKilometre;   // km -> m
//   double lat_deg = lat_rad / units::kDegree;       // rad -> deg
#pragma once

#include <numbers>

namespace lnss::units {

// Length
inline constexpr double kMetre = 1.0;
inline constexpr double kKilometre = 1000.0;                  //!< [m/km]
inline constexpr double kAstronomicalUnit = 149597870700.0;   //!< [m/au], IAU 2012 Resolution B2

// Angle
inline constexpr double kRadian = 1.0;
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kDegree = std::numbers::pi / 180.0;          //!< [rad/deg]
inline constexpr double kArcsecond = kDegree / 3600.0;               //!< [rad/arcsec]
inline constexpr double kSemicircle = std::numbers::pi;              //!< [rad/semicircle], IS-GPS-200

// Time
inline constexpr double kSecond = 1.0;
inline constexpr double kMinute = 60.0;     //!< [s/min]
inline constexpr double kHour = 3600.0;     //!< [s/h]
inline constexpr double kDay = 86400.0;     //!< [s/d]
inline constexpr double kJulianYear = 365.25 * kDay;      //!< [s/a]
inline constexpr double kJulianCentury = 36525.0 * kDay;  //!< [s/cy]
inline constexpr double kMicrosecond = 1e-6;              //!< [s/us]
inline constexpr double kNanosecond = 1e-9;               //!< [s/ns]

// Physical constants
inline constexpr double kSpeedOfLight_mps = 299792458.0;  //!< [m/s], exact (SI)

}  // namespace lnss::units
