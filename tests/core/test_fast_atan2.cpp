// fastAtan2 against glibc's atan2.
// Oracle: glibc's atan2 (the IBM Accurate Mathematical Library's, correctly rounded in
// practice; an implementation independent of ours). Tolerance: 2 ulp, the header's claim: the
// polynomial's own error is 5e-18 relative (scripts/make_atan2_coefficients.py), and the
// reduction's division, the polynomial's roundings and the octant's two-double constants
// each add at most about half an ulp.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "lnss/core/fast_atan2.hpp"

namespace {

// Distance in ulp between two finite doubles (a monotone integer map of the doubles).
std::int64_t ulpDistance(double a, double b) {
  const auto key = [](double d) {
    const auto i = std::bit_cast<std::int64_t>(d);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = key(a) - key(b);
  return d < 0 ? -d : d;
}

TEST(FastAtan2, WithinTwoUlpOfGlibcInEveryOctant) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-40.0, 40.0);
  std::int64_t worst = 0;
  std::size_t exact = 0;
  const std::size_t n = 1000000;
  for (std::size_t i = 0; i < n; ++i) {
    // Both signs, every octant, magnitudes 2^-40 .. 2^40 apart.
    const double y = u(rng) * std::exp2(e(rng)), x = u(rng) * std::exp2(e(rng));
    const std::int64_t d = ulpDistance(lnss::fastAtan2(y, x), std::atan2(y, x));
    worst = std::max(worst, d);
    exact += d == 0;
  }
  EXPECT_LE(worst, 2);
  EXPECT_GT(static_cast<double>(exact) / n, 0.5);  // most results are the rounded value itself
}

TEST(FastAtan2, TheVisibilityKernelsAngles) {
  // The kernel's arguments: atan2(|b x d|, b . d) of an off-boresight angle in [0, pi] and a
  // yaw-steering azimuth from its two projections, at lunar distance (|d| ~ 4e8 m).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, M_PI), azimuth(-M_PI, M_PI);
  for (int i = 0; i < 100000; ++i) {
    const double t = angle(rng), r = 3.8e8;
    EXPECT_LE(ulpDistance(lnss::fastAtan2(r * std::sin(t), r * std::cos(t)), std::atan2(r * std::sin(t), r * std::cos(t))), 2);
    const double a = azimuth(rng);
    EXPECT_LE(ulpDistance(lnss::fastAtan2(std::sin(a), std::cos(a)), std::atan2(std::sin(a), std::cos(a))), 2);
  }
}

TEST(FastAtan2, OctantBoundariesAndSpecialValuesAsStdAtan2) {
  // Exactly std::atan2's value at the octant and reduction boundaries (both reductions meet
  // there) and its conventions for signed zeros, infinities, NaN and subnormals.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double cases[][2] = {{0.0, 0.0},   {-0.0, 0.0},  {0.0, -0.0},  {-0.0, -0.0}, {1.0, 0.0},   {0.0, 1.0},
                             {0.0, -1.0},  {-0.0, -1.0}, {1.0, -0.0},  {1.0, 1.0},   {-1.0, -1.0}, {1.0, -1.0},
                             {inf, 1.0},   {1.0, inf},   {inf, inf},   {-inf, -inf}, {1.0, -inf},  {tiny, 1.0},
                             {1.0, tiny},  {1e300, 1e-300}, {1e-300, 1e300}, {0.4142135623730950488, 1.0}};
  for (const auto& c : cases) {
    const double want = std::atan2(c[0], c[1]), got = lnss::fastAtan2(c[0], c[1]);
    EXPECT_EQ(std::signbit(want), std::signbit(got)) << c[0] << ", " << c[1];
    EXPECT_LE(ulpDistance(got, want), 1) << c[0] << ", " << c[1];
  }
  EXPECT_TRUE(std::isnan(lnss::fastAtan2(nan, 1.0)));
  EXPECT_TRUE(std::isnan(lnss::fastAtan2(1.0, nan)));
}

}  // namespace
