// lnss/orbit/force_model.hpp — the equations of motion of a lunar orbiter, as one interface.
//
// Concept: a ForceModel gives the acceleration of a spacecraft about the Moon. Conventions:
// Moon-centred, ICRF axes (FrameId::MoonInertial), SI units (m, m/s, m/s^2); time is seconds
// dt_s since the model's reference epoch (an Epoch difference, so TAI/TDB-consistent to the
// 1.7 ms TDB-TT wobble, irrelevant for forces). Implementations: the lunar spherical-harmonic
// field plus Earth/Sun third bodies and optional SRP (lunar_force_model.hpp), and simpler ones
// for tests (two-body, CR3BP-like point masses). Propagators and correctors see only this.
//
//   const ForceModel& f = ...;
//   Eigen::Vector3d a_mps2 = f.acceleration(3600.0, r_m, v_mps);   // one hour after reference
#pragma once

#include <Eigen/Core>

#include "lnss/time/epoch.hpp"

namespace lnss::orbit {

class ForceModel {
 public:
  virtual ~ForceModel() = default;
  //! Acceleration [m/s^2] at referenceEpoch() + dt_s, position r_m [m] and velocity v_mps
  //! [m/s] in MoonInertial. Must not throw inside the integration span it was built for.
  virtual Eigen::Vector3d acceleration(double dt_s, const Eigen::Vector3d& r_m,
                                       const Eigen::Vector3d& v_mps) const = 0;
  virtual const Epoch& referenceEpoch() const = 0;
};

/*! Point-mass third-body perturbation on a spacecraft about a central body.
 *  Given:    r_sc_m    spacecraft position relative to the central body [m]
 *            r_body_m  third-body position relative to the central body [m]
 *            gm_m3ps2  third body's GM [m^3/s^2]
 *  Returned: the direct minus the indirect (central-body) term [m/s^2].
 *  Notes:    written as Battin's f(q) form would be more robust for |r_sc| << |r_body|;
 *            at Moon-orbiter scales (|r_sc|/|r_body| < 2e-2 for Earth, < 1e-4 for the Sun)
 *            the plain difference loses < 1e-9 relative, far below the force model's fidelity.
 *  Reference: Montenbruck & Gill, Satellite Orbits (2000), eq. 3.37. */
inline Eigen::Vector3d thirdBodyAcceleration(const Eigen::Vector3d& r_sc_m,
                                             const Eigen::Vector3d& r_body_m, double gm_m3ps2) {
  const Eigen::Vector3d d = r_body_m - r_sc_m;
  const double dn = d.norm(), bn = r_body_m.norm();
  return gm_m3ps2 * (d / (dn * dn * dn) - r_body_m / (bn * bn * bn));
}

}  // namespace lnss::orbit
