// lnss/time/time_scales.hpp — the relativistic coordinate time scales at the edges of Epoch:
// TCG (geocentric), and the named constants of the lunar scales TCL and LTC.
//
// Concept: an Epoch stays an instant counted in TAI (epoch.hpp). The scales here are linear
// (TCG) or defined through the metric (TCL, LTC: lnss/relativity), so they are functions and
// constants, not TimeScale values: TCG - TT is exact from its definition, and the lunar scales
// need an ephemeris, which the time module must not know about.
//
// Definitions
//   * TT/TCG: dTT/dTCG = 1 - L_G, L_G = 6.969290134e-10 (IAU 2000 Resolution B1.9, defining
//     constant); TT = TCG = 1977-01-01T00:00:32.184 at 1977-01-01T00:00:00 TAI (event at the
//     geocentre), i.e. TCG - TT = L_G/(1 - L_G) (JD_TT - T0) 86400 s, T0 = 2443144.5003725.
//   * TCL: coordinate time of the Lunar Celestial Reference System (IAU 2024 Resolution II),
//     related to TCG/TCB through the metric (lnss/relativity/metric.hpp).
//   * LTC ("lunar time", coordinated): TCL scaled so that a clock at rest on the mean selenoid
//     keeps it on average, dLTC/dTCL = 1 - L_L, L_L = W0_L / c^2 — the lunar analogue of TT.
//     Still being standardised: L_L is a setting (relativity::ProperTimeSettings::ltc_l_l);
//     kDefaultLtcLL is our default.
//
//   const double dt_s = timescales::tcgMinusTt_s(Epoch::parse("2025-11-09T00:00", TimeScale::UTC));  // ~0.716 s
//   const Jd2 tcg = timescales::toTcgJd2(t);
//   const Epoch back = timescales::fromTcgJd2(tcg);             // == t to ~1 ns
#pragma once

#include "lnss/core/constants.hpp"
#include "lnss/core/units.hpp"
#include "lnss/time/epoch.hpp"

namespace lnss::timescales {

//! L_G = 1 - dTT/dTCG [-]: IAU 2000 Resolution B1.9 (defining constant).
inline constexpr double kLG = 6.969290134e-10;
//! T0 [JD, TT]: 1977-01-01T00:00:32.184 TT, where TT = TCG (= TCB, = TCL: IAU 2024 Res. II).
inline constexpr double kT0JdTT = 2443144.5003725;

//! Potential of the mean selenoid W0_L [m^2/s^2]: a sphere of the IAU mean radius plus the
//! centrifugal potential at its equator, GM_M / R_M + (w_M R_M)^2 / 2 = 2.821929e6 (the
//! rotation adds 10.7 m^2/s^2, 4e-6 relative). A spherical selenoid: the degree-2 field
//! (J2 = 2.03e-4) moves the equipotential by < 1e-3 relative, the order of the open choice of
//! the LTC reference surface itself. Ashby & Patla (2024), AJ 168:112, Sect. 2.2, use the same
//! form (their L_m = 3.14e-11).
inline constexpr double kLunarSelenoidPotential_m2ps2 =
    constants::kMoonGm_m3ps2 / constants::kMoonMeanRadius_m +
    0.5 * (constants::kMoonRotationRate_radps * constants::kMoonMeanRadius_m) *
        (constants::kMoonRotationRate_radps * constants::kMoonMeanRadius_m);
//! Default L_L = W0_L / c^2 = 3.13982e-11 [-] (provisional: LTC is being standardised).
inline constexpr double kDefaultLtcLL =
    kLunarSelenoidPotential_m2ps2 / (units::kSpeedOfLight_mps * units::kSpeedOfLight_mps);

/*! TCG - TT [s] at t.
 *  Given:    t  the instant
 *  Returned: L_G/(1 - L_G) (JD_TT - T0) 86400 [s] (~0.716 s in 2025, growing 2.2 ms per year)
 *  Reference: IAU 2000 Resolution B1.9; IERS Conventions (2010) Eq. (10.5); ERFA eraTttcg. */
double tcgMinusTt_s(const Epoch& t);
//! TCG as a two-part Julian Date (jd1 = TT's jd1, jd2 carries the offset).
Jd2 toTcgJd2(const Epoch& t);
//! The instant whose TCG reading is `tcg` (inverse of toTcgJd2, exact to ~1e-9 s: the
//! division by 1 - L_G is done on the day fraction since T0).
Epoch fromTcgJd2(const Jd2& tcg);

//! L_B = 1 - dTDB/dTCB [-] and TDB0 [s]: IAU 2006 Resolution B3 (defining constants).
inline constexpr double kLB = 1.550519768e-8;
inline constexpr double kTdb0_s = -6.55e-5;

/*! TCB - TDB [s] at t: (L_B (JD_TCB - T0) 86400 - TDB0), i.e. TDB = TCB - L_B (JD_TCB - T0) 86400
 *  + TDB0 (IAU 2006 Resolution B3; ERFA eraTdbtcb): ~20.3 s in 2025. */
double tcbMinusTdb_s(const Epoch& t);
//! TCB as a two-part Julian Date (jd1 = TDB's jd1, jd2 carries the offset).
Jd2 toTcbJd2(const Epoch& t);
//! The instant whose TCB reading is `tcb` (inverse of toTcbJd2, exact to ~1e-9 s).
Epoch fromTcbJd2(const Jd2& tcb);

}  // namespace lnss::timescales
