// lnss/orbit/propagator.hpp — numerical orbit propagation with Boost.Odeint's adaptive
// Runge-Kutta-Fehlberg 7(8).
//
// Concept: a NumericalPropagator integrates ẍ = a(t, r, v) of a ForceModel from a state at
// one epoch, with odeint's error-controlled runge_kutta_fehlberg78 (make_controlled) and
// integrate_times, so the outputs land exactly on a regular grid (no interpolation of
// outputs). It returns the samples and a summary (accepted steps, step sizes, function
// evaluations). Spans may be negative (backwards in time), e.g. for correctors.
//
// Conventions: states are PosVel in MoonInertial (Moon-centred, ICRF axes), m and m/s; times
// are seconds from the force model's referenceEpoch() (dt_s) or Epochs at the boundary. The
// error tolerance is odeint's per-step test, |err_i| <= abs_tol + rel_tol (|x_i| + h |x_i'|),
// on the state [r, T v] with T = time_scale_s: velocities are integrated scaled by T so that
// one tolerance in metres covers both halves (a velocity error δv counts as the δv T position
// error it causes over T; T = 1000 s ~ r/v of a low lunar orbit). Without the scaling a
// 1 mm tolerance would allow 1 mm/s per step, i.e. km after 61 days.
// Impact: a step ending below kImpactRadius_m (1728 km, the lowest lunar terrain, ~1729 km
// at Antoniadi crater, minus margin) throws NumericalError naming the UTC epoch.
//
//   PropagatorSettings ps;                                 // 1e-5 m, 1e-12, 600 s
//   NumericalPropagator prop(force_model, ps);
//   PropagationResult res = prop.propagate(x0, Duration::days(61), Duration::seconds(60));
//   res.samples.back().pv;  res.stats.accepted_steps;
#pragma once

#include <cstdint>
#include <vector>

#include "lnss/frames/frames.hpp"
#include "lnss/orbit/force_model.hpp"

namespace lnss::orbit {

//! Radius below which a trajectory has hit the Moon [m] (1737.4 km mean minus ~9.4 km).
inline constexpr double kImpactRadius_m = 1728.0e3;

struct PropagatorSettings {
  double abs_tol_m = 1e-5;   //!< [m] absolute error per step, on r and on T v (see above)
  double rel_tol = 1e-12;    //!< [-] relative error per step
  double max_step_s = 600.0; //!< [s] largest step the controller may take
  double initial_step_s = 10.0;  //!< [s] first trial step
  double time_scale_s = 1000.0;  //!< [s] T in the scaled state [r, T v]

  void validate() const;
};

struct PropagationStatistics {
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
   *            or when odeint's step-size control fails (500 rejections in a row). */
  PropagationResult propagate(const PosVel& x0, const Duration& span, const Duration& step) const;
  /*! The same between two offsets from the reference epoch, final state only (no grid):
   *  x(t_end_s) from x(t_start_s). For correctors; stats filled if non-null. */
  PosVel propagateTo(const PosVel& x, double t_start_s, double t_end_s,
                     PropagationStatistics* stats = nullptr) const;

  const PropagatorSettings& settings() const { return settings_; }

 private:
  PropagationStatistics run(std::vector<double>& times_s, const PosVel& x0,
                            std::vector<StateVector>* out, PosVel* final_state) const;
  const ForceModel* force_;
  PropagatorSettings settings_;
};

}  // namespace lnss::orbit
