// Process noise Q(dt) of the two-state clock.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "lnss/core/units.hpp"
#include "lnss/timing/process_noise.hpp"

using namespace lnss::timing;

TEST(ProcessNoise, MatchesQuadratureOfTheContinuousModel) {
  // Oracle: Q = int_0^dt Phi(s) diag(S_f, S_g) Phi(s)^T ds by composite Simpson (exact for the
  // cubic integrand, so only rounding remains: 1e-12 relative).
  for (const ClockModel& c : builtinClocks()) {
    for (double dt : {1.0, 60.0, 3600.0}) {
      const double sf = c.h0 / 2, sg = 2 * M_PI * M_PI * c.h_m2;
      Eigen::Matrix2d I = Eigen::Matrix2d::Zero();
      const int n = 200;
      for (int i = 0; i <= n; ++i) {
        const double s = dt * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        const Eigen::Matrix2d F = transition(s);
        I += w * F * Eigen::Vector2d(sf, sg).asDiagonal() * F.transpose();
      }
      I *= dt / (3 * n);
      const Eigen::Matrix2d Q = processNoiseExact_s(c.h0, c.h_m2, dt);
      EXPECT_NEAR(Q(0, 0), I(0, 0), 1e-12 * I(0, 0)) << c.name << " dt " << dt;
      EXPECT_NEAR(Q(0, 1), I(0, 1), 1e-12 * std::abs(I(0, 0)) + 1e-300) << c.name;
      EXPECT_NEAR(Q(1, 1), I(1, 1), 1e-12 * std::abs(I(1, 1)) + 1e-300) << c.name;
      // processNoise = that + 2 h_-1 dt^2 on Q11, times c^2.
      const Eigen::Matrix2d Qm = processNoise(c, dt);
      const double c2 = lnss::units::kSpeedOfLight_mps * lnss::units::kSpeedOfLight_mps;
      EXPECT_NEAR(Qm(0, 0), c2 * (I(0, 0) + 2 * c.h_m1 * dt * dt), 1e-12 * Qm(0, 0));
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Qm);
      EXPECT_GE(es.eigenvalues().minCoeff(), -1e-15 * es.eigenvalues().maxCoeff());
    }
  }
}

TEST(ProcessNoise, MatchesMonteCarloOfTheClockModel) {
  // Oracle: the clock's stochastic differential model integrated with 600 Euler-Maruyama
  // sub-steps per dt (white FM phase increments + random-walk frequency), 20000 paths. The
  // sample covariance of the state change over dt has standard error
  // sqrt((Q_ij^2 + Q_ii Q_jj) / N) per element; tolerance 5 standard errors plus the Euler
  // bias of Q11 (relative 1 / sub-steps).
  const double h0 = 1e-20, hm2 = 1e-26, dt = 60.0;
  const double sf = h0 / 2, sg = 2 * M_PI * M_PI * hm2;
  const int sub = 600, N = 20000;
  const double h = dt / sub;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (int p = 0; p < N; ++p) {
    double x = 0, y = 0;
    for (int i = 0; i < sub; ++i) {
      x += y * h + std::sqrt(sf * h) * g(rng);
      y += std::sqrt(sg * h) * g(rng);
    }
    S += Eigen::Vector2d(x, y) * Eigen::RowVector2d(x, y);
  }
  S /= N;
  const Eigen::Matrix2d Q = processNoiseExact_s(h0, hm2, dt);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const double se = std::sqrt((Q(i, j) * Q(i, j) + Q(i, i) * Q(j, j)) / N);
      EXPECT_NEAR(S(i, j), Q(i, j), 5 * se + std::abs(Q(i, j)) / sub) << i << j;
    }
}

TEST(ProcessNoise, FlickerTermGivesTwoHm1AllanVarianceAtTheStep) {
  // Oracle (derived here): independent phase increments of variance q over dt give
  // sigma_y^2(dt) = E[(d2 - d1)^2] / (2 dt^2) = q / dt^2. With q = 2 h_-1 dt^2 this is 2 h_-1,
  // the documented 1/ln2 = 1.44 over-bound of the flicker floor 2 ln2 h_-1.
  const ClockModel fl{"fl", 0.0, 1e-24, 0.0, 0.0};
  const double dt = 60.0, c2 = lnss::units::kSpeedOfLight_mps * lnss::units::kSpeedOfLight_mps;
  const double avar = processNoise(fl, dt)(0, 0) / c2 / (dt * dt);
  EXPECT_NEAR(avar / (2 * std::log(2.0) * fl.h_m1), 1 / std::log(2.0), 1e-12);
}
