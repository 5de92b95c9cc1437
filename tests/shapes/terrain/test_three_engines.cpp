// The three engines agree on the same segments. Oracles: the LOLA LDEM_4 heights (NASA PDS, ../shared/reference/moon-dem, whose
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

TEST(ThreeEngines, CgalEmbreeAndAnalyticAgreeOnASphereOutsideTheSilhouetteBand) {
  // 100 000 segments from a GPS-like shell to points near the Moon limb, Moon icosphere mesh.
  // Disagreements are allowed only when the analytic grazing distance g lies in the band
  // [-(depth + 2 m), +2 m]: the inscribed mesh lies inside the sphere by at most `depth`.
  const double r_moon = 1737.4e3;
  const int level = 7;  // 327 680 triangles
  TriangleMesh moon = tessellateSphere(r_moon, level, FrameId::MoonME);
  TriangleMesh earth = tessellateEllipsoid(6378137.0, 6356752.314245, 5, FrameId::ITRF);
  // How far the inscribed mesh lies inside the true surface: the largest r_max - (distance of
  // a face plane from the centre), reached at a face centroid (deeper than any edge midpoint:
  // the chord sagitta alone under-estimates it by ~4/3).
  auto sagitta = [](const TriangleMesh& m) {
    double plane_min = 1e300;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& p0 = m.vertices_m[t[0]];
      const Eigen::Vector3d n = (m.vertices_m[t[1]] - p0).cross(m.vertices_m[t[2]] - p0).normalized();
      plane_min = std::min(plane_min, std::abs(n.dot(p0)));
    }
    return m.maxRadius_m() - plane_min;
  };
  const double band_lo = -(sagitta(moon) + 2.0), band_hi = 2.0;
  // Segments from the far side of the GPS shell also graze the Earth: its own band.
  const double earth_band_lo = -(sagitta(earth) + 2.0);

  const BodyPose earth_pose{};  // Earth at the origin
  const BodyPose moon_pose{Eigen::Matrix3d::Identity(), Eigen::Vector3d(3.844e8, 0, 0)};
  AnalyticOccluderSettings as;
  AnalyticOccluder analytic(as);
  EmbreeOccluder embree(earth, moon, EmbreeOccluderSettings{});
  CgalAabbOccluder cgal(earth, moon);
  for (Occluder* o : std::initializer_list<Occluder*>{&analytic, &embree, &cgal}) o->setPoses(earth_pose, moon_pose);

  std::mt19937_64 rng(20251109);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> off(-5e3, 5e3);
  const int n = 100000;
  std::vector<Segment> segs;
  std::vector<double> g_moon, g_earth;
  segs.reserve(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d u(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d from = 2.656e7 * u.normalized();
    // Aim past the Moon so the line grazes its limb by -5..+5 km.
    const Eigen::Vector3d d = (moon_pose.translation_m - from).normalized();
    Eigen::Vector3d side = d.cross(Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng))).normalized();
    // The lateral offset is scaled so the line passes the Moon's centre at r_moon + off.
    const double L = (moon_pose.translation_m - from).norm();
    const Eigen::Vector3d to = moon_pose.translation_m + (r_moon + off(rng)) * (L + 1e7) / L * side + 1e7 * d;
    segs.push_back({from, to});
    g_moon.push_back(grazingDistance_m(from - moon_pose.translation_m, to - moon_pose.translation_m,
                                       Ellipsoid::sphere(r_moon)));
    g_earth.push_back(grazingDistance_m(from, to, Ellipsoid::spheroid(6378137.0, 6356752.314245)));
  }
  std::vector<Blocker> a(n), e(n), c(n);
  analytic.occluded(segs, a);
  embree.occluded(segs, e);
  cgal.occluded(segs, c);
  int outside_band = 0, ec_disagree = 0, grazing = 0;
  for (int i = 0; i < n; ++i) {
    const bool in_band = (g_moon[i] > band_lo && g_moon[i] < band_hi) ||
                         (g_earth[i] > earth_band_lo && g_earth[i] < band_hi);
    grazing += in_band;
    if (!in_band && (a[i] != e[i] || a[i] != c[i])) {
      ++outside_band;
      ADD_FAILURE() << "segment " << i << ": analytic " << toString(a[i]) << ", embree " << toString(e[i])
                    << ", cgal " << toString(c[i]) << ", g_moon " << g_moon[i] << " m, g_earth " << g_earth[i]
                    << " m, |from| " << segs[i].from_m.norm();
    }
    // The two mesh engines see the same triangles: they may differ only within the float
    // budget of Embree's hybrid path (< 2 m) of the mesh surface, which the band also covers.
    if (e[i] != c[i] && !in_band) ++ec_disagree;
  }
  RecordProperty("segments", n);
  RecordProperty("in_band", grazing);
  EXPECT_EQ(outside_band, 0) << "band [" << band_lo << ", " << band_hi << "] m";
  EXPECT_EQ(ec_disagree, 0);
}
