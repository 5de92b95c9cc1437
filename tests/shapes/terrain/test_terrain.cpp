// The terrain Moon changes which lines of sight are blocked near the limb, and the three
// engines agree. Oracles: the LOLA LDEM_4 heights (NASA PDS, ../shared/reference/moon-dem, whose
// README gives the highest point: +10 504.0 m at 5.375 N, 201.375 E), the closed-form sphere
// (analytic engine) and CGAL's exact-predicate AABB tree as the mesh reference.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "lnss/core/units.hpp"
#include "lnss/shapes/analytic_occluder.hpp"
#include "lnss/shapes/builders.hpp"
#include "lnss/shapes/cgal_occluder.hpp"
#include "lnss/shapes/dem.hpp"
#include "lnss/shapes/embree_occluder.hpp"
#include "lnss/shapes/mesh_check.hpp"

using namespace lnss;
using namespace lnss::shapes;

namespace {

const std::filesystem::path kDem = std::filesystem::path(LNSS_SHARED_REFERENCE_DIR) / "moon-dem" / "LDEM_4.LBL";

// A line 2 000 000 km long tangent to the sphere of radius r_tangent at the planetocentric
// point (lat, lon), in the Moon frame (the Moon at the origin of the common frame).
Segment tangentSegment(double lat_deg, double lon_deg, double r_tangent_m) {
  const double la = lat_deg * units::kDegree, lo = lon_deg * units::kDegree;
  const Eigen::Vector3d n(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
  const Eigen::Vector3d t = n.cross(Eigen::Vector3d::UnitZ()).normalized();  // east, horizontal
  const Eigen::Vector3d p = r_tangent_m * n;
  return {p - 1e9 * t, p + 1e9 * t};
}

}  // namespace

TEST(TerrainMoon, Ldem4MeshPassesCgalChecksAndBlocksAGrazingLineTheSphereClears) {
  if (!std::filesystem::exists(kDem)) GTEST_SKIP() << "no ../shared/reference/moon-dem";
  const Dem dem = readPds3Dem(kDem);
  TriangleMesh moon = demToMesh(dem, 2);  // every 2nd pixel: 0.5 deg, ~15 km at the equator
  const MeshReport report = checkMesh(moon, /*repair=*/false, 1737.4e3);
  (void)report;  // refusals throw; a clean DEM mesh needs no repair
  TriangleMesh earth = tessellateEllipsoid(6378137.0, 6356752.314245, 5, FrameId::ITRF);
  const BodyPose far_earth{Eigen::Matrix3d::Identity(), Eigen::Vector3d(3.844e8, 0, 0)};
  const BodyPose moon_pose{};  // Moon frame = common frame

  AnalyticOccluder sphere(AnalyticOccluderSettings{});
  EmbreeOccluder terrain(earth, moon, EmbreeOccluderSettings{});
  CgalAabbOccluder reference(earth, moon);
  for (Occluder* o : std::initializer_list<Occluder*>{&sphere, &terrain, &reference}) o->setPoses(far_earth, moon_pose);

  // 3 km above the mean sphere over the highest terrain (+10.5 km): the sphere says clear, the
  // terrain blocks; 20 km above, every engine says clear; 3 km below the mean sphere over the
  // same point, everything blocks.
  const std::vector<Segment> segs{tangentSegment(5.375, 201.375, 1737.4e3 + 3e3),
                                  tangentSegment(5.375, 201.375, 1737.4e3 + 20e3),
                                  tangentSegment(5.375, 201.375, 1737.4e3 - 3e3)};
  std::vector<Blocker> s(segs.size()), e(segs.size()), c(segs.size());
  sphere.occluded(segs, s);
  terrain.occluded(segs, e);
  reference.occluded(segs, c);
  EXPECT_EQ(s[0], Blocker::None);
  EXPECT_EQ(e[0], Blocker::Moon);
  EXPECT_EQ(c[0], Blocker::Moon);
  for (const auto* v : {&s, &e, &c}) {
    EXPECT_EQ((*v)[1], Blocker::None);
    EXPECT_EQ((*v)[2], Blocker::Moon);
  }
}


// Oracle: CGAL's exact-predicate AABB tree on the same terrain mesh. One million segments from
// 400 000 km to the Moon's neighbourhood, 40 % of them tangent to the terrain within -5..+15 km
// of the mean sphere (where the terrain decides): the hybrid Embree engine, whose exact band
// hands lines within 4 m of the surface to the exact test, must agree on every one.
TEST(TerrainMoon, EmbreeHybridEqualsCgalOnAMillionSegments) {
  if (!std::filesystem::exists(kDem)) GTEST_SKIP() << "no ../shared/reference/moon-dem";
  const Dem dem = readPds3Dem(kDem);
  TriangleMesh moon = demToMesh(dem, 2);
  TriangleMesh earth = tessellateEllipsoid(6378137.0, 6356752.314245, 4, FrameId::ITRF);
  const BodyPose far_earth{Eigen::Matrix3d::Identity(), Eigen::Vector3d(3.844e8, 0, 0)};
  EmbreeOccluder terrain(earth, moon, EmbreeOccluderSettings{});
  CgalAabbOccluder reference(earth, moon);
  terrain.setPoses(far_earth, BodyPose{});
  reference.setPoses(far_earth, BodyPose{});
  std::mt19937_64 g(2026);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto unit = [&] { return Eigen::Vector3d(nd(g), nd(g), nd(g)).normalized(); };
  std::vector<Segment> segs;
  segs.reserve(1000000);
  for (int i = 0; i < 1000000; ++i) {
    if (i % 5 < 2) {  // tangent to the terrain shell
      const Eigen::Vector3d n = unit();
      const Eigen::Vector3d t = n.cross(unit()).normalized();
      const Eigen::Vector3d p = (1737.4e3 + (-5e3 + 20e3 * u(g))) * n;
      segs.push_back({p - 4e8 * t, p + 5e6 * t});
    } else {  // far to anywhere within 10 000 km of the Moon
      segs.push_back({4e8 * unit(), 1e7 * u(g) * unit()});
    }
  }
  std::vector<Blocker> e(segs.size()), c(segs.size());
  terrain.occluded(segs, e);
  reference.occluded(segs, c);
  std::size_t differ = 0, blocked = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    differ += e[i] != c[i];
    blocked += c[i] != Blocker::None;
  }
  std::printf("terrain: %zu segments, %zu blocked, Embree hybrid vs CGAL disagreements %zu, exact tests %llu\n", segs.size(),
              blocked, differ, static_cast<unsigned long long>(terrain.lastStats().exact_tests));
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(blocked, 100000u);
}
