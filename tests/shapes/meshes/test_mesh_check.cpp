// checkMesh: clean meshes pass untouched; repairable defects are repaired and reported; the
// rest is refused with an InputError naming the failed check. Oracle: defects are built by hand
// on a known-clean icosphere, so the expected repair or refusal is known exactly.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "lnss/core/constants.hpp"
#include "lnss/core/units.hpp"
#include "lnss/core/error.hpp"
#include "lnss/shapes/builders.hpp"
#include "lnss/shapes/mesh_check.hpp"

using namespace lnss;
using namespace lnss::shapes;

namespace {
TriangleMesh moon(int level = 3) { return tessellateSphere(constants::kMoonMeanRadius_m, level, FrameId::MoonME); }

std::string refusalField(TriangleMesh m, bool repair = true, double radius_m = 0.0) {
  try {
    checkMesh(m, repair, radius_m);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(accepted)";
}

bool mentions(const MeshReport& r, const std::string& word) {
  for (const std::string& s : r.repairs) {
    if (s.find(word) != std::string::npos) return true;
  }
  return false;
}
}  // namespace

TEST(MeshCheck, FlippedFaceIsReorientedAndReported) {
  TriangleMesh m = moon();
  std::swap(m.triangles[7][1], m.triangles[7][2]);
  EXPECT_EQ(refusalField(m, false), "orientation");
  const MeshReport r = checkMesh(m, true);
  ASSERT_EQ(r.repairs.size(), 1u) << r.summary();
  EXPECT_TRUE(mentions(r, "flipped 1 face")) << r.summary();
  // Now clean: every face outward (signed volume equals the untouched mesh's).
  TriangleMesh ref = moon();
  EXPECT_NEAR(enclosedVolume_m3(m), enclosedVolume_m3(ref), 1e-9 * enclosedVolume_m3(ref));
  EXPECT_TRUE(checkMesh(m, false).repairs.empty());
}

TEST(MeshCheck, InsideOutMeshIsReversedAndReported) {
  TriangleMesh m = moon();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_LT(enclosedVolume_m3(m), 0.0);
  const MeshReport r = checkMesh(m, true);
  EXPECT_TRUE(mentions(r, "reversed 1280")) << r.summary();
  EXPECT_GT(r.volume_m3, 0.0);
}

TEST(MeshCheck, DegenerateFaceIsRemovedAndReported) {
  TriangleMesh m = moon();
  m.triangles.push_back({3, 3, 5});
  EXPECT_EQ(refusalField(m, false), "degenerate faces");
  const MeshReport r = checkMesh(m, true);
  EXPECT_TRUE(mentions(r, "removed 1 degenerate")) << r.summary();
  EXPECT_EQ(r.triangles, 1280u);
}

TEST(MeshCheck, OpenMeshIsRefused) {
  TriangleMesh m = moon();
  m.triangles.pop_back();
  EXPECT_EQ(refusalField(m), "closed");
}

TEST(MeshCheck, SelfIntersectingMeshIsRefused) {
  // Two overlapping spheres in one mesh: each closed and manifold, together they cross.
  TriangleMesh m = moon(2);
  TriangleMesh b = moon(2);
  const auto n = static_cast<std::uint32_t>(m.vertices_m.size());
  for (const Eigen::Vector3d& v : b.vertices_m) m.vertices_m.push_back(v + Eigen::Vector3d(1e6, 0, 0));
  for (auto t : b.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  EXPECT_EQ(refusalField(m), "self-intersections");
}

TEST(MeshCheck, NanVertexEmptyAndBadIndexAreRefused) {
  TriangleMesh m = moon();
  m.vertices_m[4].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusalField(m), "vertices");
  EXPECT_EQ(refusalField(TriangleMesh{}), "triangles");
  TriangleMesh bad = moon();
  bad.triangles[0][0] = 99999;
  EXPECT_EQ(refusalField(bad), "triangles");
}

TEST(MeshCheck, MoonInKilometresIsRefusedAsSuch) {
  TriangleMesh km = tessellateSphere(constants::kMoonMeanRadius_m / units::kKilometre, 3, FrameId::MoonME);
  km.name = "moon_km.obj";
  try {
    checkMesh(km, true, constants::kMoonMeanRadius_m);
    FAIL() << "accepted a km-scaled Moon";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "scale");
    EXPECT_EQ(e.file(), "moon_km.obj");
    EXPECT_NE(std::string(e.what()).find("1000x too small"), std::string::npos) << e.what();
  }
}

TEST(MeshCheck, NonManifoldVertexIsRepairedOrRefused) {
  // Two tetrahedra sharing one vertex (a bow-tie): CGAL duplicates the vertex; the two copies
  // coincide, so the touching point may then count as a self-intersection. Either outcome is
  // explicit; what must not happen is a silent acceptance.
  TriangleMesh m;
  m.name = "bowtie";
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}};
  try {
    const MeshReport r = checkMesh(m, true);
    EXPECT_TRUE(mentions(r, "non-manifold")) << r.summary();
  } catch (const InputError& e) {
    std::printf("bow-tie refused: %s\n", e.what());
    EXPECT_EQ(e.field(), "self-intersections");
  }
  EXPECT_EQ(refusalField(m, false), "manifold");
}

// Oracle: the sphere radius. A 2k-triangle icosphere-like mesh has edges of angle θ ≈
// sqrt(8π/2000) ≈ 0.11 rad, so a chord sags by R·θ²/8 ≈ 1.6e-3 R: vertex radii may move by a
// few times that under Lindstrom–Turk placement; 1 % in radius and 2 % in volume are the bounds.
TEST(MeshCheck, SimplifyTwentyThousandToTwoThousandStaysClosed) {
  TriangleMesh s = moon(5);
  ASSERT_EQ(s.triangles.size(), 20480u);
  const auto t0 = std::chrono::steady_clock::now();
  TriangleMesh lod = simplify(s, 2000);
  const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NEAR(static_cast<double>(lod.triangles.size()), 2000.0, 20.0);
  const MeshReport r = checkMesh(lod, false, constants::kMoonMeanRadius_m);
  const double dr = std::max(constants::kMoonMeanRadius_m - r.min_radius_m, r.max_radius_m - constants::kMoonMeanRadius_m);
  const double v0 = 4.0 / 3.0 * std::numbers::pi * std::pow(constants::kMoonMeanRadius_m, 3);
  const double dv = std::abs(r.volume_m3 - v0) / v0;
  std::printf("simplify 20480 -> %zu triangles in %.2f s: max |r - R| = %.0f m (%.2e R), volume "
              "error %.2e\n", lod.triangles.size(), dt_s, dr, dr / constants::kMoonMeanRadius_m, dv);
  EXPECT_LT(dr, 0.01 * constants::kMoonMeanRadius_m);
  EXPECT_LT(dv, 0.02);
}
