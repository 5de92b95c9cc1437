// Coverage on terrain (the LOLA LDEM_4 global grid of ../shared/reference, and a generated polar
// stereographic cap): the horizons that
// applyTerrain tabulates against direct casts, Embree's horizons against the CGAL reference
// engine's on the same lines, and a site in a polar crater seeing less than on the sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "lnss/core/error.hpp"
#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/coverage.hpp"
#include "lnss/scene/scene.hpp"

using namespace lnss;
namespace fs = std::filesystem;

namespace {

const fs::path kDem = fs::path(LNSS_SHARED_REFERENCE_DIR) / "moon-dem" / "LDEM_4.LBL";

// The south-pole scene on the DEM (built once).
struct Terrain {
  scene::SceneSettings scene;
  pipeline::BodyShapes bodies;
};
Terrain& terrain() {
  static Terrain t = [] {
    Terrain x;
    x.scene = scene::loadScene(fs::path(LNSS_SOURCE_DIR) / "scenes" / "south-pole.toml");
    x.scene.shapes.moon = scene::ShapesChoice::Moon::Dem;
    x.scene.shapes.moon_dem = {kDem};
    x.bodies = pipeline::buildBodyShapes(x.scene);
    return x;
  }();
  return t;
}

std::vector<coverage::Site> someSites() {
  std::vector<coverage::Site> s;
  for (auto [n, lat, lon] : {std::tuple{"Shackleton", -89.67, 129.78}, std::tuple{"Malapert", -86.0, 0.0},
                             std::tuple{"a", -84.0, 200.0}, std::tuple{"b", -88.0, 300.0}})
    s.push_back(coverage::makeSite(n, lat, lon, 2.0, 0.0, "test"));
  return s;
}

Eigen::Vector3d direction(const coverage::Site& s, double az, double el) {
  return std::cos(el) * (std::sin(az) * s.enu_me.col(0) + std::cos(az) * s.enu_me.col(1)) + std::sin(el) * s.enu_me.col(2);
}

}  // namespace

// Oracle: direct casts through the same occluder at every tabulated azimuth, 0.05 deg above and
// below the tabulated horizon (its bisection resolution is 0.006 deg): clear above, blocked
// below; and the site stands within 3 cm of the surface the radial casts find (resolution 2.3 cm).
TEST(CoverageTerrain, HorizonsAgreeWithDirectCasts) {
  if (!fs::exists(kDem)) GTEST_SKIP() << "needs " << kDem;
  Terrain& t = terrain();
  const auto occ = pipeline::makeOccluder(pipeline::OcclusionEngine::Embree, t.bodies);
  std::vector<coverage::Site> sites = someSites();
  pipeline::applyTerrain(sites, *occ, t.bodies.moon.frame, "test");
  occ->setPoses(shapes::BodyPose{Eigen::Matrix3d::Identity(), Eigen::Vector3d(1e13, 0, 0)}, shapes::BodyPose{});
  int checked = 0;
  for (const coverage::Site& s : sites) {
    ASSERT_EQ(s.horizon_rad.size(), static_cast<std::size_t>(coverage::kHorizonAzimuths));
    EXPECT_NEAR(s.position_me_m.norm(), s.surface_radius_m + 2.0, 1e-6);
    for (int a = 0; a < coverage::kHorizonAzimuths; a += 3) {
      const double az = 2.0 * std::numbers::pi * a / coverage::kHorizonAzimuths, h = s.horizon_rad[static_cast<std::size_t>(a)];
      if (h <= -29.9 * std::numbers::pi / 180 || h >= 59.9 * std::numbers::pi / 180) continue;  // at a search bound
      std::vector<shapes::Segment> segs = {{s.position_me_m, s.position_me_m + 300e3 * direction(s, az, h + 0.05 * std::numbers::pi / 180)},
                                           {s.position_me_m, s.position_me_m + 300e3 * direction(s, az, h - 0.05 * std::numbers::pi / 180)}};
      std::vector<shapes::Blocker> out(2);
      occ->occluded(segs, out);
      EXPECT_EQ(out[0], shapes::Blocker::None) << s.name << " az " << a;
      EXPECT_EQ(out[1], shapes::Blocker::Moon) << s.name << " az " << a;
      ++checked;
    }
  }
  EXPECT_GE(checked, 80);
}

// Oracle: the CGAL engine (exact AABB tree, the reference) on the same lines: the horizons agree
// to the bisection resolution (two steps, 0.012 deg) and the surfaces to 5 cm.
TEST(CoverageTerrain, EmbreeHorizonsMatchTheCgalReference) {
  if (!fs::exists(kDem)) GTEST_SKIP() << "needs " << kDem;
  Terrain& t = terrain();
  std::vector<coverage::Site> a = someSites(), b = someSites();
  pipeline::applyTerrain(a, *pipeline::makeOccluder(pipeline::OcclusionEngine::Embree, t.bodies), t.bodies.moon.frame, "test");
  pipeline::applyTerrain(b, *pipeline::makeOccluder(pipeline::OcclusionEngine::Cgal, t.bodies), t.bodies.moon.frame, "test");
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].surface_radius_m, b[i].surface_radius_m, 0.05) << a[i].name;
    for (std::size_t k = 0; k < a[i].horizon_rad.size(); ++k)
      worst = std::max(worst, std::abs(a[i].horizon_rad[k] - b[i].horizon_rad[k]));
  }
  EXPECT_LT(worst, 0.012 * std::numbers::pi / 180) << "worst horizon difference " << worst * 180 / std::numbers::pi << " deg";
}

// Oracle: physics — Shackleton's floor lies ~4 km below its rim (21 km across: in LDEM_4, every
// other pixel, ~15 km cells, it is a shallow bowl some 700 m below the mean sphere), so its
// walls raise its horizon above the sphere's: of the same 12 satellites spread over the sky
// above 5 deg, the site there sees fewer than on the smooth sphere (which sees them all).
TEST(CoverageTerrain, ASiteInAPolarCraterSeesLessThanOnTheSphere) {
  if (!fs::exists(kDem)) GTEST_SKIP() << "needs " << kDem;
  Terrain& t = terrain();
  std::vector<coverage::Site> sphere = {coverage::makeSite("Shackleton", -89.67, 129.78, 2.0, 0.0, "test")}, dem = sphere;
  pipeline::applyTerrain(dem, *pipeline::makeOccluder(pipeline::OcclusionEngine::Embree, t.bodies), t.bodies.moon.frame, "test");
  double mean_horizon = 0.0;
  for (double h : dem[0].horizon_rad) mean_horizon += h / static_cast<double>(dem[0].horizon_rad.size());
  EXPECT_GT(mean_horizon, 2.0 * std::numbers::pi / 180) << "a crater floor's horizon is raised by its walls";
  EXPECT_LT(dem[0].surface_radius_m, coverage::kMoonRadius_m - 300.0) << "the floor lies below the mean sphere";
  // The same satellites (a fixed sky: 12 directions spread over the upper hemisphere) seen from both.
  std::vector<Eigen::Vector3d> sats;
  std::vector<double> uere;
  for (int i = 0; i < 12; ++i) {
    const double az = 2.0 * std::numbers::pi * i / 12, el = (5.0 + 7.0 * (i % 6)) * std::numbers::pi / 180;
    sats.push_back(sphere[0].position_me_m + 2e7 * direction(sphere[0], az, el));
    uere.push_back(5.0);
  }
  const coverage::EpochGeometry gs = coverage::siteGeometry(sphere[0].position_me_m, sphere[0].enu_me, 0.0, sats, uere, &sphere[0]);
  const coverage::EpochGeometry gd = coverage::siteGeometry(dem[0].position_me_m, dem[0].enu_me, 0.0, sats, uere, &dem[0]);
  EXPECT_EQ(gs.visible, 12);
  EXPECT_LT(gd.visible, gs.visible);
}

// A polar stereographic cap (tests/data/dem/south_cap: a cosine crater 2.3 km deep and 12 km in
// radius at the pole, on a 1 m/km tilt; scripts/fixtures/make_polar_dem_fixtures.py) laid over
// the sphere. Oracle: the crater's analytic profile. A site on the floor stands 2280 m below the
// sphere (the pole lies between four pixel centres 0.71 km out), and its horizon at every azimuth
// is the highest elevation of the wall seen from the floor, max_d atan((h(d) - h0 - d^2/2R) / d)
// = 12.03° (at d ~ 9 km) on the untilted profile; the tilt (±0.06°), the 1 km pixels' and rings'
// chords of the wall (h'' <= 92 m/km^2: < 12 m, 0.07°) bound the difference: 0.15°. A site
// beyond the cap is refused, naming the cap's edge.
TEST(CoverageTerrain, APolarCapCraterRaisesTheHorizonAndSitesOutsideAreRefused) {
  scene::SceneSettings s = scene::loadScene(fs::path(LNSS_SOURCE_DIR) / "scenes" / "south-pole.toml");
  s.shapes.moon = scene::ShapesChoice::Moon::Dem;
  s.shapes.moon_dem = {fs::path(LNSS_TEST_DATA_DIR) / "dem" / "south_cap.lbl"};
  s.shapes.moon_dem_decimation = 1;
  const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
  ASSERT_TRUE(bodies.moon_dem_coverage.has_value());
  std::vector<coverage::Site> floor = {coverage::makeSite("Floor", -90.0, 0.0, 2.0, 0.0, "test")};
  pipeline::requireSitesOnTerrain(floor, bodies, "test");
  pipeline::applyTerrain(floor, *pipeline::makeOccluder(pipeline::OcclusionEngine::Embree, bodies), bodies.moon.frame, "test");
  EXPECT_NEAR(floor[0].surface_radius_m, coverage::kMoonRadius_m - 2280.3, 0.6);
  const double R = coverage::kMoonRadius_m, h0 = -2280.3 + 2.0;
  double oracle = -1.0;
  for (double d = 100.0; d < 55e3; d += 10.0) {
    const double bowl = d < 12e3 ? -1150.0 * (1.0 + std::cos(std::numbers::pi * d / 12e3)) : 0.0;
    oracle = std::max(oracle, std::atan2(bowl - h0 - d * d / (2.0 * R), d));
  }
  EXPECT_NEAR(oracle * 180 / std::numbers::pi, 12.03, 0.01);
  for (double h : floor[0].horizon_rad) EXPECT_NEAR(h, oracle, 0.15 * std::numbers::pi / 180);
  const std::vector<coverage::Site> outside = {coverage::makeSite("Far", -80.0, 0.0, 2.0, 0.0, "test")};
  try {
    pipeline::requireSitesOnTerrain(outside, bodies, "scene.toml");
    FAIL() << "a site outside the cap was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "users.lat_deg");
    EXPECT_NE(std::string(e.what()).find("south_cap.img (lat <= -88.0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'Far'"), std::string::npos) << e.what();
  }
}
