// lnss/orbit/kepler.hpp — classical (Keplerian) elements <-> Cartesian state, and the
// closed-form two-body motion.
//
// Conventions: elements refer to a named reference frame (its x-y plane is the reference
// plane, x the reference direction); angles in radians, distances in metres, GM in m^3/s^2.
// Elliptic orbits only (0 <= e < 1); e >= 1 is an InputError where an ellipse is needed.
// Angles follow Vallado, "Fundamentals of Astrodynamics and Applications", 4th ed.,
// algorithms 9 (RV2COE) and 10 (COE2RV); Kepler's equation by Newton iteration.
//
//   KeplerElements k{9750.5e3, 0.7, 63.5 * units::kDegree, 0.0, 90 * units::kDegree, 0.0};
//   PosVel rv = keplerToCartesian(k, constants::kMoonGm_m3ps2);
//   PosVel later = propagateTwoBody(rv, constants::kMoonGm_m3ps2, 3600.0);
#pragma once

#include "lnss/core/constants.hpp"
#include "lnss/core/state.hpp"

namespace lnss::orbit {


struct KeplerElements {
  double semi_major_axis_m;   //!< [m]
  double eccentricity;        //!< [-], 0 <= e < 1
  double inclination_rad;     //!< [rad]
  double raan_rad;            //!< [rad]
  double arg_periapsis_rad;   //!< [rad]
  double mean_anomaly_rad;    //!< [rad]
};

//! Solves Kepler's equation M = E - e sin E for E [rad] (|error| < 1e-15 rad).
double eccentricAnomaly(double mean_anomaly_rad, double eccentricity);
//! Elements -> state in the elements' frame. Throws InputError for e outside [0, 1) or a <= 0.
PosVel keplerToCartesian(const KeplerElements& k, double gm_m3ps2);
//! The eccentricity vector v x h / gm - r / |r| of a state (any conic: |e| >= 1 when unbound).
Eigen::Vector3d eccentricityVector(const PosVel& pv, double gm_m3ps2);
//! State -> elements (elliptic only; throws InputError if the state is not bound).
KeplerElements cartesianToKepler(const PosVel& pv, double gm_m3ps2);
//! Two-body motion of `pv` over `dt_s` seconds (any sign), through the elements.
PosVel propagateTwoBody(const PosVel& pv, double gm_m3ps2, double dt_s);

}  // namespace lnss::orbit
