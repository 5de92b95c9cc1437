// lnss/timing/allan.hpp — the overlapping Allan deviation of phase data and its confidence.
//
// Concept: from time-error (phase) samples x_i [s] at spacing tau0, the overlapping Allan
// variance at tau = m tau0 is (NIST SP 1065, Riley 2008, eq. 14)
//   sigma_y^2(tau) = 1 / (2 (N - 2m) tau^2) * sum_{i=0}^{N-2m-1} (x_{i+2m} - 2 x_{i+m} + x_i)^2.
// Its equivalent degrees of freedom (edf) depend on the noise type; the approximations of
// Howe, Allan & Barnes (1981), NIST SP 1065 Table 5, give chi-square confidence intervals:
//   sigma_true^2 in [edf s^2 / chi2_{1-a/2}(edf), edf s^2 / chi2_{a/2}(edf)].
//
//   double avar = overlappingAllanVariance(phase_s, 60.0, 16);
//   double nu = overlappingAvarEdf(PowerLawNoise::WhiteFm, phase_s.size(), 16);
#pragma once

#include <cstddef>
#include <span>

namespace lnss::timing {

enum class PowerLawNoise { WhiteFm, FlickerFm, RandomWalkFm };

//! Overlapping Allan variance of phase samples phase_s [s] spaced tau0_s [s], at tau = m tau0.
//! Requires N >= 2m + 1 samples (throws std::invalid_argument otherwise; a programming error).
double overlappingAllanVariance(std::span<const double> phase_s, double tau0_s, std::size_t m);

//! edf of the overlapping Allan variance for N phase samples at averaging factor m
//! (Howe, Allan & Barnes 1981; NIST SP 1065 Table 5).
double overlappingAvarEdf(PowerLawNoise noise, std::size_t n_phase, std::size_t m);

}  // namespace lnss::timing
