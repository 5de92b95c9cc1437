// lnss/timing/filter.hpp — the two-state timing Kalman filter, with no hidden state.
//
// Concept (the paper, sec. 2; Brown & Hwang 2012 ch. 9; GTSAM-style functional filter): the
// state x = (bias_m, drift_mps) at an epoch with covariance P is a value; predict and update
// return new states and keep nothing between calls.
//  * predict: x' = Phi x, P' = Phi P Phi^T + Q(dt), Phi = [1 dt; 0 1], Q from
//    process_noise.hpp (h0, h_-1, h_-2, scaled by c^2).
//  * update: the residuals of the visible satellites (pseudorange -> bias, pseudorange rate ->
//    drift, diagonal R). With a diagonal R the pseudoranges together are exactly one scalar
//    measurement of the bias (their information-weighted mean, variance 1 / sum 1/r_i), the
//    rates one of the drift; these two are processed in Joseph form
//    P+ = (I - K H) P (I - K H)^T + K R K^T, which stays symmetric positive definite in
//    floating point where the short form (I - K H) P does not (Bucy & Joseph 1968).
// After every step the covariance is checked (checkCovariance): symmetric to 1e-9 relative and
// positive definite, else NumericalError. Index enum instead of magic numbers: kBias, kDrift.
//
//   ClockState s{t0, Eigen::Vector2d::Zero(), P0};
//   s = predict(s, builtinClock("CSAC"), Duration::seconds(60));
//   s = update(s, measurements);      // std::span<const ClockMeasurement>
#pragma once

#include <Eigen/Core>
#include <span>

#include "lnss/time/duration.hpp"
#include "lnss/time/epoch.hpp"
#include "lnss/timing/clock.hpp"
#include "lnss/timing/measurement.hpp"

namespace lnss::timing {

enum StateIndex : int { kBias = 0, kDrift = 1 };

struct ClockState {
  Epoch epoch;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();  //!< (bias [m], drift [m/s])
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();  //!< [m^2, m^2/s; m^2/s, m^2/s^2]
};

//! Time update over dt (> 0).
ClockState predict(const ClockState& s, const ClockModel& clock, Duration dt);
//! Measurement update with every residual in `z` (no-op for an empty span), Joseph form.
ClockState update(const ClockState& s, std::span<const ClockMeasurement> z);

//! Throws NumericalError (saying `where`) unless P is finite, symmetric within 1e-9 of
//! sqrt(P00 P11) and positive definite (P00 > 0, P11 > 0, P00 P11 - P01^2 > 0).
void checkCovariance(const Eigen::Matrix2d& P, const char* where);

}  // namespace lnss::timing
