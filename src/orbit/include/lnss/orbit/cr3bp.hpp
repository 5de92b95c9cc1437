// lnss/orbit/cr3bp.hpp — the Earth-Moon circular restricted three-body problem (CR3BP):
// equations of motion with the state transition matrix, L2, the Jacobi constant, and L2 halo
// orbits by differential correction and continuation (the first stage of the NRHO design,
// nrho.hpp).
//
// Conventions (the one place in lnss where quantities are nondimensional; every such name
// ends in _nd):
//   * Frame: barycentric rotating. x from the Earth towards the Moon, z along the orbital
//     angular momentum of the primaries, y = z x x. The Earth sits at (-mu, 0, 0), the Moon at
//     (1 - mu, 0, 0); L2 lies beyond the Moon (x > 1 - mu).
//   * Units: length l* = Cr3bpSystem::length_m (the Earth-Moon distance), time
//     t* = sqrt(l*^3 / (GM_E + GM_M)) so that the primaries' mean motion is 1, velocity
//     l*/t*. A state is [x y z xdot ydot zdot] (Cr3bpState), derivatives w.r.t. the
//     nondimensional time tau.
//   * mu = GM_M / (GM_E + GM_M) from the DE430/DE431 GM values of kepler.hpp
//     (GM_E = 398600.435436 km^3/s^2, GM_M = 4902.800066 km^3/s^2): mu = 0.0121505842...
//     l* = 384400 km (the conventional mean distance), hence t* = 375 190 s = 4.3425 d.
//   * Halo orbits are symmetric about the x-z plane; they are stored by their apolune state
//     (y = 0, xdot = 0, zdot = 0, the x-z plane crossing farther from the Moon). The L2
//     *southern* family has its apolune below the Moon's orbital plane (z < 0) and its
//     perilune above the lunar north pole; the northern family is its z -> -z mirror.
//
//   const Cr3bpSystem sys = Cr3bpSystem::earthMoon();
//   const HaloOrbit nrho = continueL2HaloToPerilune(sys, HaloFamily::L2Southern, 4500e3);
//   double period_d = nrho.period_nd * sys.time_s / units::kDay;        // ~6.97 d
//   Cr3bpStmState end = propagateCr3bpWithStm(sys.mu, nrho.apolune_nd, nrho.period_nd);
//   // end.state ~= nrho.apolune_nd; end.stm is the monodromy matrix
#pragma once

#include <Eigen/Core>
#include <vector>

namespace lnss::orbit {

//! [x y z xdot ydot zdot], nondimensional, barycentric rotating frame.
using Cr3bpState = Eigen::Matrix<double, 6, 1>;
using Cr3bpMatrix = Eigen::Matrix<double, 6, 6>;

//! The scales of one CR3BP (see the file comment).
struct Cr3bpSystem {
  double mu;        //!< [-] GM_2 / (GM_1 + GM_2)
  double length_m;  //!< [m] l*, the primaries' distance
  double time_s;    //!< [s] t* = sqrt(l*^3 / (GM_1 + GM_2))

  double velocity_mps() const { return length_m / time_s; }  //!< [m/s] l*/t*
  //! Earth-Moon system from the DE430/DE431 GMs (kepler.hpp) and l* = 384400 km.
  static Cr3bpSystem earthMoon();
  //! From two GMs [m^3/s^2] (primary, secondary) and a distance [m]; InputError if any
  //! value is not positive or the secondary is the heavier.
  static Cr3bpSystem fromGm(double gm_primary_m3ps2, double gm_secondary_m3ps2, double length_m);
};

/*! CR3BP equations of motion.
 *  Given:    mu  mass parameter; x  state (nondimensional)
 *  Returned: dx/dtau.
 *  Notes:    xddot = 2 ydot + dOmega/dx, yddot = -2 xdot + dOmega/dy, zddot = dOmega/dz with
 *            the pseudo-potential Omega = (x^2 + y^2)/2 + (1-mu)/r1 + mu/r2.
 *  Reference: Szebehely, Theory of Orbits (1967), ch. 1 and 4. */
Cr3bpState cr3bpDerivative(double mu, const Cr3bpState& x);

//! The Jacobian A = d(dx/dtau)/dx at x (the variational equations read dPhi/dtau = A Phi).
Cr3bpMatrix cr3bpJacobian(double mu, const Cr3bpState& x);

/*! Jacobi constant C = 2 Omega - |v|^2 (Szebehely 1967, sec. 4.3), conserved along any
 *  CR3BP trajectory. */
double jacobiConstant(double mu, const Cr3bpState& x);

/*! x coordinate of L2 (nondimensional, barycentric): the root beyond the Moon of
 *  dOmega/dx = 0 on the x axis, by Newton iteration to 1e-15.
 *  Reference: Szebehely (1967) sec. 4.5 (the quintic for the distance gamma from the Moon,
 *  gamma^5 + (3-mu) gamma^4 + (3-2mu) gamma^3 - mu gamma^2 - 2 mu gamma - mu = 0, is an
 *  equivalent form used as the test oracle). */
double l2X_nd(double mu);

//! Integration tolerances of the CR3BP propagators (odeint runge_kutta_fehlberg78, controlled).
struct Cr3bpTolerances {
  double absolute = 1e-13;  //!< [-] nondimensional
  double relative = 1e-13;  //!< [-]
};

struct Cr3bpStmState {
  Cr3bpState state;  //!< x(tau)
  Cr3bpMatrix stm;   //!< Phi(tau, 0) = dx(tau)/dx(0)
  double time_nd;    //!< [-] tau reached
};

//! x(tau) from x0 at 0; tau may be negative. Boost.Odeint runge_kutta_fehlberg78, controlled.
Cr3bpState propagateCr3bp(double mu, const Cr3bpState& x0, double tau_nd,
                          const Cr3bpTolerances& tol = {});
//! x(tau) and the 6x6 state transition matrix, integrated together (42 equations).
Cr3bpStmState propagateCr3bpWithStm(double mu, const Cr3bpState& x0, double tau_nd,
                                    const Cr3bpTolerances& tol = {});
/*! Propagates (with the STM) to the first crossing of the x-z plane (y = 0) after
 *  tau_min_nd, located by Newton iteration on y to 1e-13. Throws NumericalError if no
 *  crossing happens before tau_max_nd. */
Cr3bpStmState propagateCr3bpToXzCrossing(double mu, const Cr3bpState& x0, double tau_min_nd,
                                         double tau_max_nd, const Cr3bpTolerances& tol = {});
//! States at the given increasing times (from x0 at 0), for plots and phase searches.
std::vector<Cr3bpState> sampleCr3bp(double mu, const Cr3bpState& x0,
                                    const std::vector<double>& times_nd,
                                    const Cr3bpTolerances& tol = {});

enum class HaloFamily { L2Southern, L2Northern };

//! One periodic, x-z-symmetric halo orbit.
struct HaloOrbit {
  Cr3bpState apolune_nd;      //!< state at the apolune x-z crossing (y = xdot = zdot = 0)
  Cr3bpState perilune_nd;     //!< state at the perilune x-z crossing, half a period later
  double period_nd = 0.0;     //!< [-] full period
  double perilune_radius_m = 0.0;  //!< [m] distance from the Moon's centre at perilune
  double apolune_radius_m = 0.0;   //!< [m] distance from the Moon's centre at apolune
  double jacobi_nd = 0.0;     //!< [-] Jacobi constant
  int iterations = 0;         //!< Newton iterations of the last correction
};

/*! Single-shooting differential correction of a symmetric halo orbit with z0 fixed.
 *  Given:    sys    the CR3BP; guess  (x0, 0, z0, 0, ydot0, 0), an x-z plane crossing
 *  Returned: the corrected orbit: x0 and ydot0 adjusted so that at the next x-z crossing
 *            xdot = zdot = 0 (to 1e-12), which by the mirror symmetry closes the orbit.
 *  Notes:    throws NumericalError if 50 iterations do not converge. The guess may be either
 *            crossing; the result is stored by its apolune.
 *  Reference: Howell, "Three-dimensional, periodic, 'halo' orbits", Celestial Mechanics 32
 *            (1984) 53-71, sec. 3 (the fixed-z0 update of x0 and ydot0). */
HaloOrbit correctHaloFixedZ(const Cr3bpSystem& sys, const Cr3bpState& guess);

/*! The halo with a prescribed perilune radius, by natural-parameter continuation in that
 *  radius along the L2 halo family.
 *  Given:    sys, family; perilune_radius_m  target distance from the Moon [m]
 *  Returned: the family member with that perilune radius (to 1 mm).
 *  Notes:    1) Seed: a rough apolune state near the 9:2 synodic-resonant NRHO,
 *               (x, z, ydot) = (1.0221, -0.1821, -0.1033) (Zimovan-Spreen 2020 lists
 *               the 9:2 member with a perilune near 3200 km); corrected with
 *               correctHaloFixedZ. From there the perilune radius is stepped by <= 100 km
 *               towards the target, each member solved by a 3x3 Newton iteration on
 *               (x0, z0, ydot0) with constraints xdot = zdot = 0 at the perilune crossing and
 *               the perilune radius, starting from the previous member.
 *            2) Valid in the NRHO part of the family (perilune radius 1800-20000 km);
 *               InputError outside it. NumericalError if a step does not converge.
 *  Reference: Howell (1984); Zimovan-Spreen, Howell & Davis, "Near rectilinear halo orbits
 *            and nearby higher-period dynamical structures", Celest. Mech. Dyn. Astr. 132
 *            (2020) 28. */
HaloOrbit continueL2HaloToPerilune(const Cr3bpSystem& sys, HaloFamily family,
                                   double perilune_radius_m);

}  // namespace lnss::orbit
