// lnss/gnss/sgp4.hpp — the SGP4/SDP4 analytic propagator for NORAD two-line element sets.
//
// Concept: SGP4 is the general-perturbation theory NORAD fits its TLEs with (Hoots & Roehrich,
// Spacetrack Report #3, 1980), as revised by Vallado, Crawford, Hujsak & Kelso, "Revisiting
// Spacetrack Report #3", AIAA 2006-6753. Orbits with a period below 225 min use SGP4 proper
// (J2..J4 zonal secular and periodic terms, a power-law atmosphere through B*); longer
// periods use SDP4, which adds the lunar-solar secular and long-periodic terms and, for
// 24-hour orbits (GEO: 0.8..1.2 rev/d) and eccentric 12-hour orbits (Molniya: 1.89..2.12 rev/d
// with e >= 0.5), the Earth-tesseral resonance terms integrated with the report's fixed-step
// (720 min) Euler-Maclaurin scheme. Note that GPS (e ~ 0.01) does *not* meet SDP4's half-day
// resonance condition: it gets the lunar-solar terms but no resonance integration. A TLE is only
// meaningful with this theory: its elements are SGP4 mean elements, not osculating ones.
//
// Conventions:
//   - Output frame: TEME (True Equator, Mean Equinox of date), the quasi-inertial frame of
//     SGP4. It is *not* GCRF or ITRF: converting needs the equation of the equinoxes and the
//     Earth rotation (lnss/frames owns that).
//   - Units: metres and metres per second out; minutes since the TLE epoch in.
//   - Time: the TLE epoch is UTC; `minutes_since_epoch` counts SI minutes from it.
//   - Model choices match python-sgp4's default Satrec.twoline2rv (and Vallado's C++):
//     WGS-72 constants (mu = 398600.8 km^3/s^2, Re = 6378.135 km, J2, J3, J4 of WGS-72) and
//     the "improved" operation mode 'i' (Greenwich sidereal time at epoch from the IAU-82
//     GMST formula, no AFSPC-compatibility quirks).
//   - Failures (SGP4 error codes 1..6: mean or perturbed eccentricity out of range, mean
//     motion <= 0, negative semi-latus rectum, decay below the Earth's surface) throw
//     lnss::NumericalError naming the code and the satellite.
//
//   const std::vector<TleElements> sets = readTleFile("gps.txt");
//   const Sgp4Propagator sgp4(sets.front());
//   PosVel pv0 = sgp4.propagateTeme(0.0);                       // at the TLE epoch
//   PosVel pv1 = sgp4.propagateTeme(sets.front().epoch + Duration::hours(6.0));
//   double r_m = pv1.position_m.norm();                          // TEME, metres
//
// The propagator is an immutable value: propagateTeme is const, thread-safe, and (unlike the
// reference code, which keeps the resonance integrator's last step in the satellite record)
// gives results independent of the order of calls.
#pragma once

#include <string>

#include "lnss/core/state.hpp"
#include "lnss/gnss/tle.hpp"
#include "lnss/time/epoch.hpp"

namespace lnss::gnss {

class Sgp4Propagator {
 public:
  //! Initialises SGP4 or SDP4 from a TLE; throws NumericalError for elements SGP4 cannot use
  //! (eccentricity outside [0, 1), mean motion <= 0, non-finite values).
  explicit Sgp4Propagator(const TleElements& tle);

  //! Position [m] and velocity [m/s] in TEME at `minutes_since_epoch` [min] from the TLE epoch.
  //! Throws NumericalError on an SGP4 error (decay, eccentricity out of range, ...) or when
  //! |minutes_since_epoch| exceeds kMaxMinutesFromEpoch or is not finite.
  PosVel propagateTeme(double minutes_since_epoch) const;
  //! The same at an Epoch (minutes counted from the TLE epoch in SI seconds / 60).
  PosVel propagateTeme(const Epoch& t) const;

  const Epoch& epoch() const { return epoch_; }
  int catalogNumber() const { return catalog_number_; }
  //! True when SDP4 (deep space, period >= 225 min) is in use.
  bool isDeepSpace() const { return deep_space_; }
  //! 0: none, 1: one-day (geosynchronous) resonance, 2: half-day (12 h with e >= 0.5, Molniya).
  int resonance() const { return deep_.irez; }

  //! Beyond ~190 years from epoch the theory is meaningless; refuse rather than loop forever.
  static constexpr double kMaxMinutesFromEpoch = 1.0e8;

 private:
  // Internal units are those of the theory: earth radii [er], minutes [min], radians [rad].
  // Names follow Spacetrack Report #3 / Vallado 2006 so the code can be read against them.

  //! Mean elements at epoch and their secular rates.
  struct Mean {
    double ecc = 0;                   //!< [-] eccentricity at epoch
    double incl_rad = 0;              //!< [rad] inclination at epoch
    double node_rad = 0;              //!< [rad] RAAN at epoch
    double argp_rad = 0;              //!< [rad] argument of perigee at epoch
    double m_rad = 0;                 //!< [rad] mean anomaly at epoch
    double n_rad_per_min = 0;         //!< [rad/min] Brouwer ("un-Kozai'd") mean motion
    double bstar_per_er = 0;          //!< [1/er] drag term
    double mdot_rad_per_min = 0;      //!< [rad/min] secular rate of the mean anomaly
    double argpdot_rad_per_min = 0;   //!< [rad/min] secular rate of perigee
    double nodedot_rad_per_min = 0;   //!< [rad/min] secular rate of the node
    double epoch_days_since_1950 = 0; //!< [d] epoch as days since 1949-12-31 00:00 UTC
    double gsto_rad = 0;              //!< [rad] Greenwich sidereal angle at epoch
  };

  //! Drag and short/long-period coefficients (dimensions in the comments; er = earth radii).
  struct Coefficients {
    bool simple_drag = false;  //!< isimp: perigee < 220 km or deep space -> truncated drag
    double eta = 0;            //!< [-]
    double con41 = 0;          //!< [-] 3 cos^2 i - 1
    double x1mth2 = 0;         //!< [-] 1 - cos^2 i
    double x7thm1 = 0;         //!< [-] 7 cos^2 i - 1
    double cc1_per_min = 0;    //!< [1/min] C1 * B* (semi-major axis decay, linear term)
    double cc4_per_min = 0;    //!< [1/(min er^-1)] C4 (times B* -> eccentricity rate)
    double cc5_er = 0;         //!< [er] C5 (times B* -> periodic eccentricity drag term)
    double d2_per_min2 = 0;    //!< [1/min^2] D2 (semi-major axis decay, t^2)
    double d3_per_min3 = 0;    //!< [1/min^3]
    double d4_per_min4 = 0;    //!< [1/min^4]
    double t2cof_per_min2 = 0; //!< [1/min^2] mean-longitude drag coefficients, t^2..t^5
    double t3cof_per_min3 = 0;
    double t4cof_per_min4 = 0;
    double t5cof_per_min5 = 0;
    double omgcof_rad_per_min = 0;  //!< [rad/min] perigee drag rate
    double xmcof_er = 0;       //!< [er] mean-anomaly drag coefficient (times B*)
    double nodecf_rad_per_min2 = 0; //!< [rad/min^2] node drag coefficient
    double delmo = 0;          //!< [-] (1 + eta cos M0)^3
    double sinmao = 0;         //!< [-] sin M0
    double xlcof = 0;          //!< [-] J3 long-period coefficient of the mean longitude
    double aycof = 0;          //!< [-] J3 long-period coefficient of e sin(omega)
  };

  //! SDP4: lunar-solar (and resonance) terms, Report #3 DSCOM/DPPER/DSINIT/DSPACE.
  struct DeepSpace {
    // Long-periodic lunar-solar amplitudes: s* solar, x*/e* lunar, by element
    // (e: eccentricity [-], i: inclination [rad], l: mean longitude [rad], gh: perigee
    // [rad], h: node [rad]); the suffix digits index the f2/f3/sin(zf) harmonics.
    double se2 = 0, se3 = 0, si2 = 0, si3 = 0, sl2 = 0, sl3 = 0, sl4 = 0;
    double sgh2 = 0, sgh3 = 0, sgh4 = 0, sh2 = 0, sh3 = 0;
    double ee2 = 0, e3 = 0, xi2 = 0, xi3 = 0, xl2 = 0, xl3 = 0, xl4 = 0;
    double xgh2 = 0, xgh3 = 0, xgh4 = 0, xh2 = 0, xh3 = 0;
    double zmos_rad = 0;       //!< [rad] solar mean anomaly at epoch
    double zmol_rad = 0;       //!< [rad] lunar mean anomaly at epoch
    // Values of the periodics at epoch (subtracted so the mean elements hold at epoch).
    double peo = 0, pinco_rad = 0, plo_rad = 0, pgho_rad = 0, pho_rad = 0;
    // Lunar-solar secular rates.
    double dedt_per_min = 0;        //!< [1/min]
    double didt_rad_per_min = 0;    //!< [rad/min]
    double dmdt_rad_per_min = 0;    //!< [rad/min]
    double domdt_rad_per_min = 0;   //!< [rad/min]
    double dnodt_rad_per_min = 0;   //!< [rad/min]
    // Resonance.
    int irez = 0;                   //!< 0 none, 1 synchronous, 2 half-day
    double d2201 = 0, d2211 = 0, d3210 = 0, d3222 = 0, d4410 = 0;  //!< [rad/min^2]
    double d4422 = 0, d5220 = 0, d5232 = 0, d5421 = 0, d5433 = 0;  //!< [rad/min^2]
    double del1 = 0, del2 = 0, del3 = 0;  //!< [rad/min^2] synchronous terms
    double xfact_rad_per_min = 0;   //!< [rad/min] resonance angle rate minus mean motion
    double xlamo_rad = 0;           //!< [rad] resonance angle at epoch
  };

  //! Lunar-solar long-period corrections at `t_min` (pe, pinc, pl, pgh, ph), minus the epoch
  //! values when `relative_to_epoch`.
  struct Periodics {
    double pe = 0, pinc_rad = 0, pl_rad = 0, pgh_rad = 0, ph_rad = 0;
  };
  Periodics lunarSolarPeriodics(double t_min) const;
  [[noreturn]] void fail(int code, double t_min, const std::string& what) const;

  Epoch epoch_;
  int catalog_number_ = 0;
  bool deep_space_ = false;
  Mean mean_;
  Coefficients c_;
  DeepSpace deep_;
};

}  // namespace lnss::gnss
