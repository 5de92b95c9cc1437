// lnss/orbit/propagator.hpp — numerical orbit propagation: Boost.Odeint's adaptive
// Runge-Kutta-Fehlberg 7(8), or a fixed-step Adams-Bashforth-Moulton multistep method on the
// second-order system for near-circular orbits.
//
// Concept: a NumericalPropagator integrates ẍ = a(t, r, v) of a ForceModel from a state at
// one epoch and returns the samples on a regular output grid (no interpolation of outputs) and
// a summary (accepted steps, step sizes, function evaluations). Spans may be negative
// (backwards in time), e.g. for correctors.
//
// RKF7(8): odeint's error-controlled runge_kutta_fehlberg78 (make_controlled) driven by
// integrate_times, so a step ends on every output epoch. The error tolerance is odeint's
// per-step test, |err_i| <= abs_tol + rel_tol (|x_i| + h |x_i'|), on the state [r, T v] with
// T = time_scale_s: velocities are integrated scaled by T so that one tolerance in metres covers
// both halves (a velocity error δv counts as the δv T position error it causes over T;
// T = 1000 s ~ r/v of a low lunar orbit). Without the scaling a 1 mm tolerance would allow
// 1 mm/s per step, i.e. km after 61 days.
//
// ABM (Integrator::Abm): Adams-Bashforth predictor of order q = abm_order on the q latest
// accelerations, Adams-Moulton corrector of order q + 1 (the new one added), PEC (one force
// evaluation per step, at the predicted state) or PECE (two), for the velocity v' = a and, in
// Nyström form, for the position r(t+h) = r + h v + h² ∫₀¹ (1-s) a(t+sh) ds, with ordinate
// weights computed once from the Lagrange basis. The step is the largest h <= abmStepFor(x0)
// that divides the output step, so the outputs are nodes; an end that is not on the grid is
// reached from the last node with RKF7(8).
// The first q - 1 nodes come from RKF7(8) at abs 1e-8 m, rel 1e-14 (0.19 m from the converged
// reference after 61 LLO days, tests/orbit/propagation/README.md; negligible over q steps).
// A span shorter than 2 q steps is flown with RKF7(8).
// Integrator::Auto picks ABM when the initial osculating eccentricity about the Moon is at most
// auto_max_eccentricity, else RKF7(8) (measurements in tests/orbit/propagation/README.md).
// propagateTo (single end state, for correctors and the filter's short steps) always uses
// RKF7(8).
// Impact: a step ending below kImpactRadius_m (1728 km, the lowest lunar terrain, ~1729 km
// at Antoniadi crater, minus margin) throws NumericalError naming the UTC epoch.
//
//   PropagatorSettings ps;                 // auto: ABM 10 PEC (LLO: 20 s) if e <= 0.5, else RKF7(8)
//   NumericalPropagator prop(force_model, ps);
//   PropagationResult res = prop.propagate(x0, Duration::days(61), Duration::seconds(60));
//   res.samples.back().pv;  res.stats.accepted_steps;  res.stats.integrator;
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lnss/frames/frames.hpp"
#include "lnss/orbit/force_model.hpp"

namespace lnss::orbit {

//! Radius below which a trajectory has hit the Moon [m] (1737.4 km mean minus ~9.4 km).
inline constexpr double kImpactRadius_m = 1728.0e3;

//! The integration method. Auto: Abm for near-circular orbits, Rkf78 otherwise (see above).
enum class Integrator { Rkf78, Abm, Auto };
//! "rkf78", "abm", "auto" (the scene's [propagation] integrator).
const char* integratorName(Integrator i);

struct PropagatorSettings {
  Integrator integrator = Integrator::Auto;
  // RKF7(8) (also the ABM's fall-back for a partial last step and for propagateTo).
  double abs_tol_m = 1e-5;   //!< [m] absolute error per step, on r and on T v (see above)
  double rel_tol = 1e-12;    //!< [-] relative error per step
  double max_step_s = 600.0; //!< [s] largest step the controller may take
  double initial_step_s = 10.0;  //!< [s] first trial step
  double time_scale_s = 1000.0;  //!< [s] T in the scaled state [r, T v]
  // ABM (defaults measured in tests/orbit/propagation/README.md, "Multistep").
  //! [s] largest fixed step (the step divides the output step); 0: tau_p / abm_steps_per_radian
  //! with tau_p = r_p / v_p, the time per radian at the initial osculating perilune.
  double abm_step_s = 0.0;
  //! [-] steps per radian of perilune motion when abm_step_s = 0: 56 gives the LLO 20 s, whose
  //! 61-day error vs the converged reference is 0.7 m (the old RKF7(8) default: 2.5 km).
  double abm_steps_per_radian = 56.0;
  //! [-] predictor order q (corrector q + 1), 4..16. 10: as accurate as 12 on the LLO at 20 s,
  //! and stable in PEC mode on the PCO at 300 s where 12 is not.
  int abm_order = 10;
  //! PECE (re-evaluate at the corrected state, 2 evaluations per step) instead of PEC (the
  //! predicted state's acceleration enters the history, 1 per step). PEC measured as accurate at
  //! half the cost on the LLO, so false.
  bool abm_pece = false;
  //! [-] Auto: ABM up to this initial eccentricity. The ABM's steps per revolution are
  //! 2 pi 56 sqrt(1 + e) / (1 - e)^1.5: 352 at e = 0, 1220 at 0.5, 2790 at 0.7. RKF7(8) takes
  //! 2210 (600 s grid) to 3830 (300 s nodes) evaluations per ELFO revolution (e = 0.7,
  //! measured), so the ELFO is at break-even (ABM 19% faster on 300 s nodes, 5% slower on a
  //! 600 s grid) and stays RKF7(8); at 0.5 the ABM needs about half. Measured wins: e = 0.
  double auto_max_eccentricity = 0.5;

  void validate() const;
};

/*! The method propagate() uses for x0 (Rkf78 or Abm): s.integrator unless Auto, then Abm iff
 *  the osculating eccentricity of x0 about the Moon (constants::kMoonGm_m3ps2) is
 *  <= s.auto_max_eccentricity. */
Integrator integratorFor(const PropagatorSettings& s, const PosVel& x0);
/*! The ABM's largest step for x0 [s]: s.abm_step_s, or tau_p / s.abm_steps_per_radian if it is
 *  0 (propagate() takes the largest step not above it that divides the output step). */
double abmStepFor(const PropagatorSettings& s, const PosVel& x0);
/*! A one-line description for outputs, e.g. "RKF7(8) (Boost.Odeint)" or
 *  "Adams-Bashforth-Moulton 10 PEC, h <= 20.1 s, RKF7(8) start". */
std::string integratorDescription(const PropagatorSettings& s, const PosVel& x0);

struct PropagationStatistics {
  Integrator integrator = Integrator::Rkf78;  //!< the method that flew the span (never Auto)
  double fixed_step_s = 0.0;  //!< [s] |h| of the ABM steps, 0 for RKF7(8)
  std::int64_t accepted_steps = 0;
  std::int64_t rejected_steps = 0;
  std::int64_t function_evaluations = 0;  //!< acceleration() calls
  double min_step_s = 0.0;   //!< [s] smallest |accepted step| (grid-clipped steps included)
  double max_step_s = 0.0;   //!< [s] largest |accepted step|
  double mean_step_s = 0.0;  //!< [s] |span| / accepted steps
};

struct PropagationResult {
  std::vector<StateVector> samples;  //!< MoonInertial, on the output grid (both ends included)
  PropagationStatistics stats;
};

class NumericalPropagator {
 public:
  NumericalPropagator(const ForceModel& force_model, PropagatorSettings settings);

  /*! Given:    x0     state at force_model.referenceEpoch(), MoonInertial
   *            span   signed duration to integrate (negative = backwards)
   *            step   output spacing (> 0; its sign follows span); the last sample is at
   *                   exactly t0 + span even if span is not a multiple of step
   *  Returned: the samples t0, t0 ± step, ..., t0 + span and the statistics.
   *  Notes:    throws NumericalError on impact (r < kImpactRadius_m), a non-finite state,
   *            or when odeint's step-size control fails (500 rejections in a row).
   *            The method is integratorFor(settings(), x0) (see the file comment). */
  PropagationResult propagate(const PosVel& x0, const Duration& span, const Duration& step) const;
  /*! The same between two offsets from the reference epoch, final state only (no grid):
   *  x(t_end_s) from x(t_start_s). For correctors; stats filled if non-null. */
  PosVel propagateTo(const PosVel& x, double t_start_s, double t_end_s,
                     PropagationStatistics* stats = nullptr) const;

  const PropagatorSettings& settings() const { return settings_; }

 private:
  PropagationStatistics runRkf78(const PropagatorSettings& s, std::vector<double>& times_s, const PosVel& x0,
                                 std::vector<StateVector>* out, PosVel* final_state) const;
  PropagationStatistics runAbm(const std::vector<double>& times_s, std::size_t grid_points, double step_s, const PosVel& x0,
                               std::vector<StateVector>& out) const;
  const ForceModel* force_;
  PropagatorSettings settings_;
};

}  // namespace lnss::orbit
