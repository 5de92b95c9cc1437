// True clocks: the paper's deterministic model and the stochastic power-law realisation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lnss/core/units.hpp"
#include "lnss/timing/allan.hpp"
#include "lnss/timing/metrics.hpp"
#include "lnss/timing/truth.hpp"

using namespace lnss::timing;
using lnss::units::kSpeedOfLight_mps;

TEST(PaperTruth, ConstantDriftIsTdevPerDayOverOneDay) {
  // Oracle: the paper's definition; after one day the bias equals c * TDEV_per_day exactly
  // (1440 steps of 60 s; rounding of 1440 additions only, 1e-12 relative).
  const ClockModel csac = builtinClock("CSAC");
  const ClockTruth t = paperTruth(csac, 60.0, 1440);
  EXPECT_DOUBLE_EQ(t.drift_mps.front(), kSpeedOfLight_mps * 1.5e-6 / 86400.0);
  EXPECT_NEAR(t.bias_m.back(), kSpeedOfLight_mps * 1.5e-6, 1e-12 * kSpeedOfLight_mps * 1.5e-6);
  EXPECT_EQ(t.size(), 1441u);
}

namespace {

// Overlapping ADEV of a simulated clock against eq. (1) at tau = m * 60 s. The simulated
// phase is the truth's bias / c with the deterministic drift off. The acceptance band is the
// two-sided 99.9 % chi-square interval of the overlapping estimator with the edf of Howe,
// Allan & Barnes (1981) for the noise type that dominates at that tau (the smallest edf of
// the types contributing > 10 % is used, which widens the band). With ~30 checks per test the
// chance of a false alarm is ~3 %, for a fixed seed none or always.
void expectAdevMatches(const ClockModel& clock, std::uint64_t seed, const std::vector<std::size_t>& ms) {
  constexpr std::size_t kSteps = 87840;  // 61 days at 60 s
  const ClockTruth t = stochasticTruth(clock, 60.0, kSteps, seed, Eigen::Vector2d::Zero(), false);
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = t.bias_m[i] / kSpeedOfLight_mps;
  for (std::size_t m : ms) {
    const double tau = 60.0 * static_cast<double>(m);
    const double avar = overlappingAllanVariance(x, 60.0, m);
    const double wf = clock.h0 / (2 * tau), ff = 2 * std::log(2.0) * clock.h_m1,
                 rw = 2 * M_PI * M_PI / 3 * clock.h_m2 * tau;
    const double theory = wf + ff + rw;
    double edf = 1e300;
    if (wf > 0.1 * theory) edf = std::min(edf, overlappingAvarEdf(PowerLawNoise::WhiteFm, x.size(), m));
    if (ff > 0.1 * theory) edf = std::min(edf, overlappingAvarEdf(PowerLawNoise::FlickerFm, x.size(), m));
    if (rw > 0.1 * theory) edf = std::min(edf, overlappingAvarEdf(PowerLawNoise::RandomWalkFm, x.size(), m));
    const double lo = chiSquareQuantile(0.0005, edf) / edf, hi = chiSquareQuantile(0.9995, edf) / edf;
    const double ratio = avar / theory;
    EXPECT_GT(ratio, lo) << clock.name << " tau " << tau << " s, edf " << edf;
    EXPECT_LT(ratio, hi) << clock.name << " tau " << tau << " s, edf " << edf;
    std::printf("ADEV %-8s tau %8.0f s: simulated %.4e, eq.(1) %.4e, ratio(avar) %.4f, band [%.3f, %.3f] edf %.0f\n",
                clock.name.c_str(), tau, std::sqrt(avar), std::sqrt(theory), ratio, lo, hi, edf);
  }
}

}  // namespace

TEST(StochasticTruth, AllanDeviationOfPaperClocksMatchesHCoefficients) {
  for (const ClockModel& c : builtinClocks()) expectAdevMatches(c, 7, {1, 4, 16, 64, 256, 1024});
}

namespace {

// Exact expected Allan variance of the discrete flicker model at tau = m tau0 (derived here):
// the phase second difference is tau0 sum_j c_j w_j with c = g * k, k = +1 on [m, 2m) and -1
// on [0, m), i.e. c_j = 2 S_{j-m} - S_{j-2m} - S_j with S the prefix sums of the Kasdin-Walter
// impulse response g (stationary limit, tail c_j ~ j^-3/2 summed to 4e6 terms).
double discreteFlickerAvar(double h_m1, std::size_t m) {
  const std::size_t J = 4000000;
  std::vector<double> S(J + 1);
  double g = 1.0, s = 0.0;
  for (std::size_t j = 0; j <= J; ++j) {
    if (j > 0) g *= (static_cast<double>(j) - 0.5) / static_cast<double>(j);
    s += g;
    S[j] = s;
  }
  auto Sat = [&](std::ptrdiff_t i) { return i < 0 ? 0.0 : S[static_cast<std::size_t>(i)]; };
  double sum = 0.0;
  const auto mm = static_cast<std::ptrdiff_t>(m);
  for (std::ptrdiff_t j = 0; j <= static_cast<std::ptrdiff_t>(J); ++j) {
    const double c = 2 * Sat(j - mm) - Sat(j - 2 * mm) - Sat(j);
    sum += c * c;
  }
  return M_PI * h_m1 * sum / (2.0 * static_cast<double>(m * m));  // tau0^2 cancels
}

}  // namespace

TEST(StochasticTruth, FlickerFloorMatchesTwoLn2HMinus1) {
  // Flicker FM alone: sigma_y^2 = 2 ln2 h_-1 for every tau (Barnes et al. 1971). The discrete
  // fractional-difference filter has a known small-tau excess (its spectrum departs from 1/f
  // near the Nyquist frequency). Two checks: (a) the simulation matches the exact expected
  // value of the discrete model within the 99.9 % chi-square band at every m; (b) that exact
  // value is within 6 % of 2 ln2 h_-1 for m >= 4 and within 1 % for m >= 64 (measured:
  // printed below).
  const ClockModel fl{"flicker", 0.0, 1e-24, 0.0, 0.0};
  const ClockTruth t = stochasticTruth(fl, 60.0, 87840, 11, Eigen::Vector2d::Zero(), false);
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = t.bias_m[i] / kSpeedOfLight_mps;
  const double floor = 2 * std::log(2.0) * fl.h_m1;
  for (std::size_t m : {1, 4, 16, 64, 256, 1024}) {
    const double exact = discreteFlickerAvar(fl.h_m1, m);
    const double edf = overlappingAvarEdf(PowerLawNoise::FlickerFm, x.size(), m);
    const double ratio = overlappingAllanVariance(x, 60.0, m) / exact;
    std::printf("flicker m %4zu: discrete-model avar / (2 ln2 h_-1) = %.4f; simulated / discrete = %.4f, band [%.3f, %.3f]\n",
                m, exact / floor, ratio, chiSquareQuantile(0.0005, edf) / edf, chiSquareQuantile(0.9995, edf) / edf);
    EXPECT_GT(ratio, chiSquareQuantile(0.0005, edf) / edf) << m;
    EXPECT_LT(ratio, chiSquareQuantile(0.9995, edf) / edf) << m;
    if (m >= 4) EXPECT_NEAR(exact / floor, 1.0, 0.06) << m;
    if (m >= 64) EXPECT_NEAR(exact / floor, 1.0, 0.01) << m;
  }
}

TEST(StochasticTruth, IsDeterministicInTheSeed) {
  const ClockModel c = builtinClock("MAC");
  const ClockTruth a = stochasticTruth(c, 60.0, 1000, 5), b = stochasticTruth(c, 60.0, 1000, 5),
                   d = stochasticTruth(c, 60.0, 1000, 6);
  EXPECT_EQ(a.bias_m, b.bias_m);
  EXPECT_NE(a.bias_m, d.bias_m);
}
