// Gravity files from ../shared/reference/gravity (not shipped; skipped when absent).
// Oracles: the check values of the reference README §3 (C̄20, C̄22 of LP165P and GL0660B),
// individual records read off the files, and the built-in field (which the script made from
// the same .grv: it must equal the .grv truncated, bit for bit).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "lnss/orbit/gravity_field.hpp"

using namespace lnss;
using namespace lnss::orbit;

namespace {
std::filesystem::path gravityDir() { return std::filesystem::path(LNSS_SHARED_REFERENCE_DIR) / "gravity"; }
}  // namespace

TEST(GravityReference, Lp165pCofCheckValues) {
  const auto file = gravityDir() / "LP165P.cof";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " not present";
  const GravityField f = readCofFile(file);
  EXPECT_EQ(f.degree, 165);
  EXPECT_EQ(f.order, 165);
  EXPECT_EQ(f.gm_m3ps2, 4.902801056e12);
  EXPECT_EQ(f.radius_m, 1.738e6);
  EXPECT_EQ(f.cnm(2, 0), -9.08901807506e-5);
  EXPECT_EQ(f.cnm(2, 2), 3.46354993722e-5);
  EXPECT_NEAR(-std::sqrt(5.0) * f.cnm(2, 0), 2.03237e-4, 0.5e-9);  // J2, 6 digits in the README
  // Touching fields: "RECOEF  165162" and a negative S̄ abutting C̄ ("...e-08-1.46...e-08").
  EXPECT_EQ(f.cnm(165, 162), -6.86708274131e-09);
  EXPECT_EQ(f.snm(165, 162), 1.01558137808e-08);
  EXPECT_EQ(f.cnm(165, 165), 4.41278012287e-08);
  EXPECT_EQ(f.snm(165, 165), -1.46436247594e-08);
}

TEST(GravityReference, Gl0660bGrvCheckValuesAndBuiltInField) {
  const auto file = gravityDir() / "GL0660B_deg80.grv";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " not present";
  const GravityField f = readGrvFile(file, kGl0660bGm_m3ps2, kLunarGravityRadius_m);
  EXPECT_EQ(f.degree, 80);
  EXPECT_EQ(f.cnm(2, 0), -9.092250523496001e-05);  // the file's digits; README -9.092250523496e-5
  EXPECT_NEAR(f.cnm(2, 0), -9.092250523496e-5, 1e-13 * 9.1e-5);  // README: 13 digits
  EXPECT_EQ(f.cnm(2, 2), 3.47459737791e-5);
  EXPECT_NEAR(-std::sqrt(5.0) * f.cnm(2, 0), 2.03309e-4, 0.5e-9);
  EXPECT_EQ(f.cnm(0, 0), 1.0);
  const GravityField d = defaultLunarGravity();
  const GravityField t = f.truncated(d.degree, d.order);
  ASSERT_EQ(t.c.size(), d.c.size());
  for (std::size_t k = 0; k < d.c.size(); ++k) {
    EXPECT_EQ(t.c[k], d.c[k]) << k;
    EXPECT_EQ(t.s[k], d.s[k]) << k;
  }
}

TEST(GravityReference, Gl0660bDegree80AccelerationIsGradientOfPotential) {
  // As the unit test with the random field, on the real degree-80 field; same bound.
  const auto file = gravityDir() / "GL0660B_deg80.grv";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " not present";
  const SphericalHarmonics sh(readGrvFile(file, kGl0660bGm_m3ps2, kLunarGravityRadius_m));
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(1.8e6, 1.0e7);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d r = u(rng) * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    Eigen::Vector3d fd;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d p = r, m = r;
      p[i] += 2.0;
      m[i] -= 2.0;
      fd[i] = (sh.potential(p) - sh.potential(m)) / 4.0;
    }
    worst = std::max(worst, (sh.acceleration(r) - fd).cwiseAbs().maxCoeff());
  }
  std::printf("GL0660B degree 80: max |a - grad U (FD)| = %.2e m/s^2\n", worst);
  EXPECT_LT(worst, 3e-9);
}

TEST(GravityReference, Lp165pAndGl0660bAgreeOnTheNearSideBetterThanTheFarSide) {
  // Reference README §3 test idea: LP165P (tracking mostly of the near side) and GRAIL differ
  // little on the near side and by tens of mGal on the far side. Radial gravity anomaly of
  // degrees 2..60 at the surface (R = 1738 km), sub-Earth point (0, 0) vs anti-Earth (0, 180°).
  const auto cof = gravityDir() / "LP165P.cof";
  const auto grv = gravityDir() / "GL0660B_deg80.grv";
  if (!std::filesystem::exists(cof) || !std::filesystem::exists(grv)) GTEST_SKIP() << "reference fields absent";
  auto anomalyField = [](GravityField f) {
    f = f.truncated(60, 60);
    f.c[0] = 0.0;  // drop the central term; degree 1 is zero in both
    return SphericalHarmonics(f);
  };
  const SphericalHarmonics lp = anomalyField(readCofFile(cof));
  const SphericalHarmonics gr = anomalyField(readGrvFile(grv, kGl0660bGm_m3ps2, kLunarGravityRadius_m));
  double near_mgal = 0, far_mgal = 0;
  for (double lat : {-30.0, 0.0, 30.0}) {
    for (double dlon : {-30.0, 0.0, 30.0}) {
      for (int side = 0; side < 2; ++side) {
        const double la = lat * M_PI / 180, lo = (dlon + 180.0 * side) * M_PI / 180;
        const Eigen::Vector3d r = 1738e3 * Eigen::Vector3d(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
        const double d = std::abs((lp.acceleration(r) - gr.acceleration(r)).dot(r.normalized())) * 1e5;  // mGal
        (side == 0 ? near_mgal : far_mgal) = std::max(side == 0 ? near_mgal : far_mgal, d);
      }
    }
  }
  std::printf("LP165P - GL0660B radial anomaly, degree 60: near side max %.1f mGal, far side max %.1f mGal\n", near_mgal, far_mgal);
  EXPECT_LT(near_mgal, far_mgal);
}
