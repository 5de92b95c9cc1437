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

