// lnss/ephem/body_state_table.hpp — one body's state relative to another, tabulated once:
// the hot-loop form of Ephemeris::state for the force models and the visibility run.
//
// Concept: at construction the Ephemeris is asked for positions on a uniform grid; afterwards
// state() only interpolates (cubic Hermite, lnss/core/interpolation.hpp): no ephemeris call,
// no Epoch or time-scale conversion per call. Immutable, so const calls are thread-safe.
//
// Conventions
//   * Time: t_s seconds since the table's reference epoch (either sign), as a double.
//   * Axes and units: those of Ephemeris::state (ICRF, m, m/s), target relative to center.
//   * Derivative rule: the node velocities are 5-point differences of the node positions
//     (central, one-sided 5-point formulas at the two first and last nodes), never the
//     backend's own velocities. ERFA's eraMoon98 velocity differs from the derivative of its own
//     position by 3.0 mm/s rms, 3.15 mm/s max (2025-11 .. 2026-01, hourly, against 4th-order
//     differences at 60 s; eraEpv00's Sun-Earth by 0.03 mm/s); fed to the Hermite basis
//     (h (h10 + h11) peaks at 0.096 h) that moves the interpolated Moon off the ephemeris' own
//     positions by up to 0.55 m at 1800 s nodes and 1.1 m at 1 h. The differences' truncation
//     error, h^4/30 |x^(5)|, is 3.7e-6 m/s for the ERFA Moon at h = 1 h (measured, tests/ephem),
//     and the interpolated positions stay within 1 mm (1800 s) and 2 cm (1 h) of the ephemeris.
//   * Coverage rule: the nodes run from first_s - margin_s to the first node at or past
//     last_s + margin_s, widened symmetrically to 5 nodes (the differencing stencil) when the
//     span and margin hold fewer; a query outside [firstNode_s(), lastNode_s()] throws
//     CoverageError.
//     A caller that evaluates slightly outside its span (light time before the start, the
//     integrator's stages, a differencing stencil) says so in margin_s; nothing is clamped or
//     extrapolated.
//
//   const ErfaEphemeris eph;
//   // The geocentric Moon over a 61-day run, 1800 s nodes, one hour either side.
//   const BodyStateTable moon(eph, Body::Moon, Body::Earth, start, 0.0, 61 * 86400.0, 3600.0, 1800.0);
//   PosVel r_ME = moon.state(3600.0);               // start + 1 h
//   moon.state(-7200.0);                            // throws CoverageError
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lnss/core/interpolation.hpp"
#include "lnss/core/state.hpp"
#include "lnss/ephem/ephemeris.hpp"

namespace lnss {

class BodyStateTable {
 public:
  //! An empty table: every query throws CoverageError.
  BodyStateTable() = default;

  /*! Given:    eph             the backend (only used here, not kept)
   *            target, center  the bodies (state of target relative to center)
   *            reference       t_s = 0
   *            first_s, last_s the span the caller needs, seconds since reference (any order)
   *            margin_s        >= 0, added on both sides of the span
   *            step_s          > 0, the node spacing
   *  Notes:    throws UsageError for a non-finite span, a negative margin or a step <= 0;
   *            CoverageError from the backend. Never fewer than 5 nodes (see the coverage rule). */
  BodyStateTable(const Ephemeris& eph, Body target, Body center, const Epoch& reference, double first_s,
                 double last_s, double margin_s, double step_s);

  //! Position [m] and velocity [m/s] at reference + t_s; CoverageError outside the nodes.
  PosVel state(double t_s) const {
    const interp::GridPoint g = locate(t_s);
    const interp::CubicHermite w = interp::cubicHermite(g.s, grid_.step);
    const std::size_t i = g.interval;
    return {interp::apply(w.value, r_m_[i], v_mps_[i], r_m_[i + 1], v_mps_[i + 1]),
            interp::apply(w.derivative, r_m_[i], v_mps_[i], r_m_[i + 1], v_mps_[i + 1])};
  }
  //! Position only [m] (the force models' third bodies).
  Eigen::Vector3d position_m(double t_s) const {
    const interp::GridPoint g = locate(t_s);
    const std::size_t i = g.interval;
    return interp::apply(interp::cubicHermite(g.s, grid_.step).value, r_m_[i], v_mps_[i], r_m_[i + 1], v_mps_[i + 1]);
  }

  const Epoch& referenceEpoch() const { return reference_; }
  double firstNode_s() const { return grid_.first; }  //!< [s] since reference
  double lastNode_s() const { return grid_.last(); }  //!< [s] since reference
  double step_s() const { return grid_.step; }
  const interp::UniformGrid& grid() const { return grid_; }  //!< the nodes, seconds since reference

 private:
  interp::GridPoint locate(double t_s) const {
    if (!grid_.covers(t_s)) throwCoverage(t_s);
    return grid_.locate(t_s);
  }
  [[noreturn]] void throwCoverage(double t_s) const;

  std::string name_;  //!< "Moon relative to Earth (ERFA ...)", for CoverageError
  Epoch reference_;
  interp::UniformGrid grid_;
  std::vector<Eigen::Vector3d> r_m_;    //!< [m] node positions, from the ephemeris
  std::vector<Eigen::Vector3d> v_mps_;  //!< [m/s] node velocities, differenced positions
};

}  // namespace lnss
