// Builders: the ellipsoid and sphere meshes are clean (checkMesh, no repair), their vertices lie
// on the analytic surface, and their volume is within the bound derived below.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/shapes/builders.hpp"
#include "lnss/shapes/mesh_check.hpp"

using namespace lnss;
using namespace lnss::shapes;

namespace {
//! Smallest distance from the origin to a face plane (the mesh contains that ball).
double inRadius_m(const TriangleMesh& m) {
  double r = 1e300;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices_m[t[0]];
    const Eigen::Vector3d n = (m.vertices_m[t[1]] - a).cross(m.vertices_m[t[2]] - a).normalized();
    r = std::min(r, n.dot(a));
  }
  return r;
}
}  // namespace

TEST(Builders, WgsConstants) {
  EXPECT_NEAR(constants::kWgs84B_m, 6356752.314245, 1e-6);  // NIMA TR8350.2 table 3.1
}

TEST(Builders, SphereIsCleanAndCountsMatchIcosphere) {
  for (int level : {0, 3, 5}) {
    TriangleMesh s = tessellateSphere(constants::kMoonMeanRadius_m, level, FrameId::MoonME);
    const std::size_t f = 20u << (2 * level);
    EXPECT_EQ(s.triangles.size(), f);
    EXPECT_EQ(s.vertices_m.size(), f / 2 + 2);  // Euler: V = F/2 + 2 for a closed genus-0 mesh
    const MeshReport r = checkMesh(s, false, constants::kMoonMeanRadius_m);
    EXPECT_TRUE(r.repairs.empty()) << r.summary();
    EXPECT_NEAR(r.min_radius_m, constants::kMoonMeanRadius_m, 1e-6);
    EXPECT_NEAR(r.max_radius_m, constants::kMoonMeanRadius_m, 1e-6);
  }
}

// Oracle: every vertex u ↦ diag(a, a, b)·u lies on the ellipsoid, so its radius equals the
// closed form r(φc) = a·b / sqrt(b²cos²φc + a²sin²φc) at its geocentric latitude φc, to
// rounding (1e-6 m on 6.4e6 m is ~1e-13 relative, a few ulps). Volume: the mesh is the image by
// diag(a, a, b) of a unit icosphere whose geodesic triangles tile the sphere; over each face the
// radial extent ρ(ω) is in [h_face, 1], so 4π/3·r_in³ ≤ V_unit ≤ 4π/3 with r_in the smallest face-
// plane distance, and V = a²b·V_unit (the map scales volumes by its determinant).
TEST(Builders, Wgs84EllipsoidRadiiAndVolume) {
  for (int level : {4, 6}) {
    TriangleMesh e = tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, level, FrameId::ITRF);
    const MeshReport r = checkMesh(e, false, constants::kWgs84A_m);
    EXPECT_TRUE(r.repairs.empty()) << r.summary();
    double worst_m = 0.0;
    for (const Eigen::Vector3d& v : e.vertices_m) {
      const double phi = std::atan2(v.z(), std::hypot(v.x(), v.y()));
      const double a = constants::kWgs84A_m, b = constants::kWgs84B_m;
      const double r_m = a * b / std::sqrt(b * b * std::cos(phi) * std::cos(phi) +
                                             a * a * std::sin(phi) * std::sin(phi));
      worst_m = std::max(worst_m, std::abs(v.norm() - r_m));
    }
    EXPECT_LT(worst_m, 1e-6);
    const double v_exact = 4.0 / 3.0 * std::numbers::pi * constants::kWgs84A_m * constants::kWgs84A_m * constants::kWgs84B_m;
    TriangleMesh unit = tessellateSphere(1.0, level, FrameId::ITRF);
    const double r_in = inRadius_m(unit);
    const double rel = (v_exact - r.volume_m3) / v_exact;
    EXPECT_GE(rel, -1e-12);
    EXPECT_LE(rel, 1.0 - r_in * r_in * r_in + 1e-12);
    std::printf("level %d: %zu triangles, vertex radius error %.2e m, volume deficit %.3e "
                "(bound %.3e)\n",
                level, e.triangles.size(), worst_m, rel, 1.0 - r_in * r_in * r_in);
  }
}

// Oracle: each inflated vertex is the ellipsoid point moved h along the normal, so equatorial
// vertices (the icosahedron has some at z = 0) are at a + h and all radii are in [b + h, a + h].
TEST(Builders, InflatedEllipsoidStaysAtAltitude) {
  const double h_m = 100e3;
  TriangleMesh e = tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, 5, FrameId::ITRF, h_m);
  checkMesh(e, false, constants::kWgs84A_m);
  EXPECT_NEAR(e.maxRadius_m(), constants::kWgs84A_m + h_m, 1e-6);
  EXPECT_GE(e.minRadius_m(), constants::kWgs84B_m + h_m - 1e-6);
}

TEST(Builders, BadArgumentsThrow) {
  EXPECT_THROW(tessellateSphere(-1.0, 3, FrameId::MoonME), InputError);
  EXPECT_THROW(tessellateSphere(1.0, 12, FrameId::MoonME), InputError);
  EXPECT_THROW(tessellateEllipsoid(std::nan(""), 1.0, 3, FrameId::ITRF), InputError);
}
