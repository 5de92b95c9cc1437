// The timing Kalman filter: steady state against the Riccati equation, covariance health over
// 61 days, consistency (NEES) over Monte Carlo runs, and a known-answer run.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "lnss/core/error.hpp"
#include "lnss/timing/filter.hpp"
#include "lnss/timing/metrics.hpp"
#include "lnss/timing/process_noise.hpp"
#include "lnss/timing/run.hpp"

using namespace lnss::timing;
using lnss::Duration;

namespace {

// A synthetic plan: `sats` satellites at cn0 each step, with a 40-minute outage every 6 hours
// (ECOP-like) when `outages`.
TrackingPlan syntheticPlan(std::size_t n_steps, std::size_t sats, double cn0, bool outages) {
  TrackingPlan p;
  p.step_s = 60.0;
  p.n_steps = n_steps;
  p.offsets.assign(n_steps + 2, 0);
  for (std::size_t k = 0; k <= n_steps; ++k) {
    const bool dark = outages && (k % 360) >= 320;
    const std::size_t v = dark ? 0 : sats;
    for (std::size_t i = 0; i < v; ++i) p.cn0_dbhz.push_back(cn0 + static_cast<double>(i % 3));
    p.offsets[k + 1] = p.offsets[k] + v;
  }
  return p;
}

// Independent oracle: the discrete algebraic Riccati equation of the m-step system, iterated
// to convergence in the textbook (non-Joseph, batch) form with the stacked H of all
// satellites: P- = F P+ F^T + Qm, P+ = P- - P- H^T (H P- H^T + R)^-1 H P-.
Eigen::Matrix2d dareUpdated(const ClockModel& c, const MeasurementSettings& ms, const std::vector<double>& cn0, int m) {
  const Eigen::Matrix2d F1 = transition(60.0), Q1 = processNoise(c, 60.0);
  Eigen::Matrix2d F = Eigen::Matrix2d::Identity(), Q = Eigen::Matrix2d::Zero();
  for (int i = 0; i < m; ++i) {
    Q = F1 * Q * F1.transpose() + Q1;
    F = F1 * F;
  }
  const auto n = static_cast<Eigen::Index>(cn0.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2 * n, 2), R = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    H(2 * i, 0) = 1;
    H(2 * i + 1, 1) = 1;
    R(2 * i, 2 * i) = std::pow(pseudorangeSigma_m(ms, cn0[static_cast<std::size_t>(i)]), 2);
    R(2 * i + 1, 2 * i + 1) = std::pow(rangeRateSigma_mps(ms, cn0[static_cast<std::size_t>(i)]), 2);
  }
  Eigen::Matrix2d P = Eigen::Vector2d(1e4, 1e-2).asDiagonal();
  for (int it = 0; it < 200000; ++it) {
    const Eigen::Matrix2d Pm = F * P * F.transpose() + Q;
    const Eigen::MatrixXd S = H * Pm * H.transpose() + R;
    const Eigen::Matrix2d Pn = Pm - Pm * H.transpose() * S.ldlt().solve(H * Pm);
    if ((Pn - P).cwiseAbs().maxCoeff() <= 1e-15 * Pn.cwiseAbs().maxCoeff()) return Pn;
    P = Pn;
  }
  return P;
}

}  // namespace

TEST(TimingFilter, SteadyStateCovarianceSolvesTheRiccatiEquation) {
  // The filter (sequential scalar Joseph updates) converges to the DARE solution of the batch
  // form: agreement to 1e-6 relative (both iterate to convergence; the difference is rounding
  // in two algebraically equal forms).
  const MeasurementSettings ms;
  const std::vector<double> cn0{16.0, 19.0, 23.0, 25.0};
  for (const char* name : {"CSAC", "PRS-10"}) {
    const ClockModel c = builtinClock(name);
    for (int m : {1, 5}) {
      std::vector<ClockMeasurement> z;
      for (double v : cn0) {
        ClockMeasurement q;
        q.pr_variance_m2 = std::pow(pseudorangeSigma_m(ms, v), 2);
        q.rate_variance_m2ps2 = std::pow(rangeRateSigma_mps(ms, v), 2);
        q.has_rate = true;
        z.push_back(q);
      }
      ClockState s{lnss::Epoch(), Eigen::Vector2d::Zero(), Eigen::Vector2d(1e4, 1e-2).asDiagonal()};
      for (int k = 0; k < 60000; ++k) {
        s = predict(s, c, Duration::seconds(60));
        if (k % m == m - 1) s = update(s, z);
      }
      const Eigen::Matrix2d P = dareUpdated(c, ms, cn0, m);
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          EXPECT_NEAR(s.P(i, j), P(i, j), 1e-6 * std::sqrt(P(i, i) * P(j, j))) << name << " m " << m << " " << i << j;
    }
  }
}

TEST(TimingFilter, CovarianceStaysSymmetricPositiveDefiniteOver61Days) {
  // 87,840 steps with outages, every paper clock, m = 1 and 60: runFilter checks P after every
  // predict and update (checkCovariance) and would throw NumericalError; also the 3-sigma
  // envelope must stay finite and grow during outages.
  const TrackingPlan plan = syntheticPlan(87840, 6, 16.0, true);
  for (const ClockModel& c : builtinClocks()) {
    for (int m : {1, 60}) {
      FilterSettings fs;
      fs.m = m;
      RunResult r;
      ASSERT_NO_THROW(r = runFilter(plan, c, MeasurementSettings{}, fs, 1)) << c.name << " m " << m;
      EXPECT_TRUE(std::isfinite(r.rms_bias_m));
      EXPECT_GT(r.series.bias_3sigma_m[359], r.series.bias_3sigma_m[319]) << c.name;  // end vs start of outage
    }
  }
}

TEST(TimingFilter, CovarianceCheckRefusesBadMatrices) {
  Eigen::Matrix2d P;
  P << 1, 2, 2, 1;  // indefinite
  EXPECT_THROW(checkCovariance(P, "t"), lnss::NumericalError);
  P << 1, 0.1, 0.2, 1;  // asymmetric
  EXPECT_THROW(checkCovariance(P, "t"), lnss::NumericalError);
  P << 1, 0.1, 0.1, 1;
  EXPECT_NO_THROW(checkCovariance(P, "t"));
}

TEST(TimingFilter, PredictAndUpdateReturnNewStates) {
  const ClockModel c = builtinClock("MAC");
  const ClockState s0{lnss::Epoch(), Eigen::Vector2d(10.0, 0.5), Eigen::Matrix2d::Identity()};
  const ClockState s1 = predict(s0, c, Duration::seconds(60));
  EXPECT_EQ(s1.epoch - s0.epoch, Duration::seconds(60));
  EXPECT_DOUBLE_EQ(s1.x(kBias), 40.0);
  EXPECT_EQ(s0.x(kBias), 10.0);  // unchanged input
  const ClockState s2 = update(s1, {});
  EXPECT_EQ(s2.x, s1.x);
  EXPECT_EQ(s2.P, s1.P);
  // One exact measurement (tiny variance) pins the bias.
  ClockMeasurement z;
  z.pr_residual_m = 3.0;
  z.pr_variance_m2 = 1e-12;
  const ClockState s3 = update(s1, std::span<const ClockMeasurement>(&z, 1));
  EXPECT_NEAR(s3.x(kBias), 3.0, 1e-9);
}

TEST(TimingFilter, NeesOverMonteCarloRunsIsWithinChiSquareBounds) {
  // Consistency (Bar-Shalom, Li & Kirubarajan 2001, sec. 5.4): with a truth drawn from the
  // filter's own model (stochastic truth, h_-1 = 0 so Q is exact, initial state drawn from P0,
  // measurement noise from R), the mean NEES over N runs at an epoch is chi2(2N)/N. Check 20
  // epochs spread over 2 days against the two-sided 95 % interval: at least 17 of 20 inside
  // (a consistent filter fails that with probability 1.6 %, binomial), and the grand mean
  // within 10 % of 2 (the runs x epochs average is correlated in time; its spread measured over
  // 12 seed sets is sd 0.05, so 0.2 is 4 sd). This test caught an aliasing bug that gave
  // every run the same truth (all 50 runs moved together: mean NEES 0.6 to 6.4).
  ClockModel c = builtinClock("CSAC");
  c.h_m1 = 0.0;
  const TrackingPlan plan = syntheticPlan(2880, 5, 17.0, true);
  FilterSettings fs;
  fs.m = 5;
  fs.truth = TruthModel::Stochastic;
  fs.draw_initial_truth = true;
  fs.record_timeseries = false;
  const std::size_t N = 50;
  const MonteCarloResult mc = monteCarlo(plan, c, MeasurementSettings{}, fs, 100, N);
  const double lo = chiSquareQuantile(0.025, 2.0 * N) / N, hi = chiSquareQuantile(0.975, 2.0 * N) / N;
  int inside = 0;
  for (int j = 0; j < 20; ++j) {
    const std::size_t k = 10 + static_cast<std::size_t>(j) * 143;
    const double v = mc.nees_mean[k];
    inside += (v >= lo && v <= hi);
    std::printf("NEES k %5zu: %.3f  [%.3f, %.3f]\n", k, v, lo, hi);
  }
  EXPECT_GE(inside, 17);
  double grand = 0;
  for (double v : mc.nees_mean) grand += v;
  grand /= static_cast<double>(mc.nees_mean.size());
  std::printf("NEES grand mean %.4f (expected 2)\n", grand);
  EXPECT_NEAR(grand, 2.0, 0.2);
}

TEST(TimingFilter, KnownAnswerRmsEqualsSteadyStateSigma) {
  // A synthetic clock with a known answer: truth from the model itself (h_-1 = 0), a
  // measurement every step from 4 satellites at fixed C/N0, so the error is stationary with
  // variance P+_ss, the DARE solution (independent oracle above). The mean squared bias error
  // over runs must equal P+_ss within 4 standard errors of the across-run mean.
  ClockModel c = builtinClock("PRS-10");
  c.h_m1 = 0.0;
  const MeasurementSettings ms;
  TrackingPlan plan;
  plan.step_s = 60;
  plan.n_steps = 6000;
  plan.offsets.assign(plan.n_steps + 2, 0);
  for (std::size_t k = 0; k <= plan.n_steps; ++k) {
    for (double v : {16.0, 19.0, 23.0, 25.0}) plan.cn0_dbhz.push_back(v);
    plan.offsets[k + 1] = plan.offsets[k] + 4;
  }
  const Eigen::Matrix2d Pss = dareUpdated(c, ms, {16.0, 19.0, 23.0, 25.0}, 1);
  FilterSettings fs;
  fs.truth = TruthModel::Stochastic;
  fs.draw_initial_truth = true;
  fs.initial_bias_sigma_m = std::sqrt(Pss(0, 0));  // start in steady state
  fs.initial_drift_sigma_mps = std::sqrt(Pss(1, 1));
  const MonteCarloResult mc = monteCarlo(plan, c, ms, fs, 7, 20);
  std::vector<double> msq;
  for (const auto& r : mc.runs) msq.push_back(r.rms_bias_m * r.rms_bias_m);
  double mean = 0, var = 0;
  for (double v : msq) mean += v / msq.size();
  for (double v : msq) var += (v - mean) * (v - mean) / (msq.size() - 1);
  std::printf("known answer: mean sq bias error %.4f m^2, P_ss %.4f m^2, se %.4f\n", mean, Pss(0, 0), std::sqrt(var / msq.size()));
  EXPECT_NEAR(mean, Pss(0, 0), 4 * std::sqrt(var / msq.size()));
}
