// lnss/timing/process_noise.hpp — the two-state clock model: transition and process noise.
//
// Concept: state x = (bias_m, drift_mps) = c * (time error [s], fractional frequency [1]).
// Continuous model (Brown & Hwang, "Introduction to Random Signals and Applied Kalman
// Filtering", 4th ed. 2012, sec. 9.3): bias' = drift + w_f, drift' = w_g, with white noises of
// two-sided spectral densities S_f = h0 / 2 and S_g = 2 pi^2 h_-2 (in s^2/s and 1/s; these
// reproduce the white-FM and random-walk-FM terms of the Allan variance exactly).
// Exact discretisation over dt (integral of Phi(s) diag(S_f, S_g) Phi(s)^T ds, Phi = [1 s; 0 1]):
//   Q11 = S_f dt + S_g dt^3 / 3,   Q12 = S_g dt^2 / 2,   Q22 = S_g dt                      (2)
// Flicker FM has no finite-state Markov form. Following the bias term of van Dierendonck,
// McGraw & Brown (1984, "Relationship between Allan variances and Kalman filter parameters",
// the paper's ref. for Q; also Brown & Hwang's clock model), it adds 2 h_-1 dt^2 to Q11 only
// (their cross and drift flicker terms are left out: they are not the covariance of any
// process over dt and can make Q indefinite). That bias increment reproduces an Allan
// variance of 2 h_-1 at tau = dt, 1/ln2 = 1.44 times the true flicker floor 2 ln2 h_-1
// (conservative at the filter's step), falling as 1/tau beyond it.
// Everything is scaled by c^2 to metres.
//
//   Eigen::Matrix2d Q = processNoise(builtinClock("CSAC"), 60.0);   // [m^2, m^2/s; m^2/s^2]
#pragma once

#include <Eigen/Core>

#include "lnss/timing/clock.hpp"

namespace lnss::timing {

//! State transition over dt_s [s]: [[1, dt], [0, 1]].
Eigen::Matrix2d transition(double dt_s);

/*! Given:    clock (h0, h_-1, h_-2), dt_s > 0 [s]
 *  Returned: Q(dt) of (2) plus the flicker term, in [m^2, m^2/s; m^2/s, m^2/s^2]. */
Eigen::Matrix2d processNoise(const ClockModel& clock, double dt_s);

//! The white-FM + random-walk-FM part alone (exact), in seconds: [s^2, s; s, 1].
Eigen::Matrix2d processNoiseExact_s(double h0, double h_m2, double dt_s);

}  // namespace lnss::timing
