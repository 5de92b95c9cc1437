// lnss/timing/truth.hpp — the true LNSS clock on the filter's time grid (the "Scenario").
//
// Concept: the clock error the filter tries to follow, sampled at t_k = k * step_s, k = 0..n,
// as bias [m] and drift [m/s] (c times time error and fractional frequency). Two models:
//  * paper:      the case study's truth: constant drift = c * TDEV_per_day / 86400 s, bias
//                propagated to first order, bias_k = bias_0 + drift * t_k.
//  * stochastic: a seeded realisation of the clock's power-law noise on top of that drift:
//                white FM and random-walk FM drawn exactly from the discretised two-state
//                model (Q of process_noise.hpp, eq. 2, sampled by its 2x2 Cholesky factor),
//                flicker FM from the Kasdin & Walter (1992) fractional-difference filter
//                (1 - z^-1)^(-1/2) applied to white noise of variance pi h_-1, whose one-sided
//                PSD tends to h_-1 / f (Kasdin 1995, Proc. IEEE 83(5), eq. 115), by FFT
//                convolution over the whole span. The drift state of the truth is the
//                deterministic drift + random-walk FM + flicker FM frequency; white FM only
//                moves the bias (it is not a state of the two-state model).
// Truth and measurements share one seed scheme (run.hpp), so filter tests and Monte Carlo see
// the same truth.
//
//   ClockTruth t = stochasticTruth(builtinClock("CSAC"), 60.0, 87840, 42);
//   double b_m = t.bias_m[100];
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lnss/timing/clock.hpp"

namespace lnss::timing {

struct ClockTruth {
  double step_s = 0.0;             //!< [s] grid spacing
  std::vector<double> bias_m;      //!< [m] c * time error at t_k, k = 0..n
  std::vector<double> drift_mps;   //!< [m/s] c * fractional frequency at t_k
  std::size_t size() const { return bias_m.size(); }
};

enum class TruthModel { Paper, Stochastic };

//! c * TDEV_per_day / 86400 s: the paper's constant drift [m/s].
double paperDrift_mps(const ClockModel& clock);

//! The paper's truth over n_steps steps (n_steps + 1 epochs), from bias0_m at t = 0.
ClockTruth paperTruth(const ClockModel& clock, double step_s, std::size_t n_steps, double bias0_m = 0.0);

/*! A stochastic realisation (n_steps + 1 epochs) starting at x0 = (bias_m, drift_mps), with
 *  the deterministic drift paperDrift_mps added on top only if add_paper_drift. Deterministic
 *  in `seed` (std::mt19937_64 + std::normal_distribution of libstdc++). */
ClockTruth stochasticTruth(const ClockModel& clock, double step_s, std::size_t n_steps, std::uint64_t seed,
                           const Eigen::Vector2d& x0 = Eigen::Vector2d::Zero(), bool add_paper_drift = true);

//! Flicker-FM fractional frequency samples (n values, dimensionless) by the Kasdin-Walter
//! filter; exposed for tests.
std::vector<double> flickerFrequency(double h_m1, std::size_t n, std::uint64_t seed);

}  // namespace lnss::timing
