// Kepler elements and two-body motion. Oracles: the closed form (energy, angular momentum,
// period), and Vallado (2013) Example 2-6 for COE -> RV (p = 11067.790 km, e = 0.83285,
// i = 87.87 deg, RAAN = 227.89 deg, w = 53.38 deg, nu = 92.335 deg about the Earth with
// mu = 398600.4418 km^3/s^2 -> r = (6525.368, 6861.532, 6449.119) km,
// v = (4.902279, 5.533140, -1.975710) km/s).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/kepler.hpp"

using namespace lnss;
using namespace lnss::orbit;

TEST(Kepler, ReproducesValladoExample2_6) {
  const double mu = 398600.4418e9, deg = units::kDegree;
  const double p = 11067.790e3, e = 0.83285, nu = 92.335 * deg;
  const double E = 2.0 * std::atan(std::sqrt((1 - e) / (1 + e)) * std::tan(nu / 2));
  const KeplerElements k{p / (1 - e * e), e, 87.87 * deg, 227.89 * deg, 53.38 * deg, E - e * std::sin(E)};
  const PosVel rv = keplerToCartesian(k, mu);
  // The book prints 3 decimals of km and 6 of km/s: 1 m and 1 mm/s bound the comparison.
  EXPECT_NEAR(rv.position_m.x(), 6525.368e3, 1.0);
  EXPECT_NEAR(rv.position_m.y(), 6861.532e3, 1.0);
  EXPECT_NEAR(rv.position_m.z(), 6449.119e3, 1.0);
  EXPECT_NEAR(rv.velocity_mps.x(), 4902.279, 1e-3);
  EXPECT_NEAR(rv.velocity_mps.y(), 5533.140, 1e-3);
  EXPECT_NEAR(rv.velocity_mps.z(), -1975.710, 1e-3);
}

TEST(Kepler, RoundTripsForEveryPaperEccentricity) {
  const double deg = units::kDegree;
  for (const KeplerElements& k : {KeplerElements{9750.5e3, 0.7, 63.5 * deg, 0.1, 90 * deg, 0.3},
                                  KeplerElements{1837.4e3, 0.0, 28.5 * deg, 0.0, 0.0, 1.0},
                                  KeplerElements{4737.4e3, 1e-4, 75 * deg, 90 * deg, 10 * deg, 2.0},
                                  KeplerElements{5000e3, 0.95, 120 * deg, 4.0, 5.0, 6.0}}) {
    const PosVel rv = keplerToCartesian(k, constants::kMoonGm_m3ps2);
    const PosVel back = keplerToCartesian(cartesianToKepler(rv, constants::kMoonGm_m3ps2), constants::kMoonGm_m3ps2);
    // Pure double round trip: 1e-9 relative of the position magnitude.
    EXPECT_LT((back.position_m - rv.position_m).norm(), 1e-9 * rv.position_m.norm());
    EXPECT_LT((back.velocity_mps - rv.velocity_mps).norm(), 1e-9 * rv.velocity_mps.norm());
  }
}

TEST(TwoBody, ConservesEnergyAndReturnsAfterOnePeriod) {
  const KeplerElements k{9750.5e3, 0.7, 1.1, 0.0, 1.5707963, 0.0};
  const PosVel x0 = keplerToCartesian(k, constants::kMoonGm_m3ps2);
  const double period_s = units::kTwoPi * std::sqrt(std::pow(k.semi_major_axis_m, 3) / constants::kMoonGm_m3ps2);
  // The ELFO's 24.0 h period (DESIGN.md: a = 9750.5 km is the semi-major axis).
  EXPECT_NEAR(period_s / 3600.0, 24.0, 0.05);
  const PosVel x1 = propagateTwoBody(x0, constants::kMoonGm_m3ps2, period_s);
  EXPECT_LT((x1.position_m - x0.position_m).norm(), 1e-3);
  auto energy = [](const PosVel& x) {
    return x.velocity_mps.squaredNorm() / 2 - constants::kMoonGm_m3ps2 / x.position_m.norm();
  };
  const PosVel xh = propagateTwoBody(x0, constants::kMoonGm_m3ps2, 0.37 * period_s);
  EXPECT_NEAR(energy(xh), energy(x0), 1e-9 * std::abs(energy(x0)));
  EXPECT_LT((xh.position_m.cross(xh.velocity_mps) - x0.position_m.cross(x0.velocity_mps)).norm(),
            1e-9 * x0.position_m.cross(x0.velocity_mps).norm());
}

TEST(Kepler, RefusesOpenOrbits) {
  EXPECT_THROW(keplerToCartesian({1e7, 1.0, 0, 0, 0, 0}, constants::kMoonGm_m3ps2), InputError);
  EXPECT_THROW(keplerToCartesian({-1e7, 0.5, 0, 0, 0, 0}, constants::kMoonGm_m3ps2), InputError);
  EXPECT_THROW(cartesianToKepler({{2e6, 0, 0}, {0, 5000, 0}}, constants::kMoonGm_m3ps2), InputError);
}
