// Test-local mesh helpers (until shapes/builders.* land): an icosphere mapped onto an ellipsoid.
// Level n has 20 * 4^n triangles (5: 20 480, 7: 327 680, 8: 1 310 720); vertices lie exactly
// on the ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 = 1, faces CCW seen from outside.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "lnss/shapes/mesh.hpp"

namespace lnss::shapes::testing {

inline TriangleMesh icosphere(int level, double a_m, double b_m, double c_m, FrameId frame) {
  TriangleMesh m;
  m.name = "icosphere level " + std::to_string(level);
  m.frame = frame;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::unordered_map<std::uint64_t, std::uint32_t> mid;
    mid.reserve(f.size() * 2);
    auto midpoint = [&](std::uint32_t i, std::uint32_t j) {
      const std::uint64_t key = (std::uint64_t(std::min(i, j)) << 32) | std::max(i, j);
      auto [it, fresh] = mid.try_emplace(key, static_cast<std::uint32_t>(v.size()));
      if (fresh) v.push_back((v[i] + v[j]).normalized());
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    g.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const std::uint32_t ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]),
                          ca = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], ab, ca});
      g.push_back({tri[1], bc, ab});
      g.push_back({tri[2], ca, bc});
      g.push_back({ab, bc, ca});
    }
    f.swap(g);
  }
  m.vertices_m.reserve(v.size());
  for (const auto& p : v) m.vertices_m.emplace_back(p.x() * a_m, p.y() * b_m, p.z() * c_m);
  m.triangles = std::move(f);
  return m;
}

//! Max sagitta of a tessellation of the unit sphere after scaling by 1/(a,b,c): 1 - the
//! smallest face-plane distance from the centre (an upper bound of how far the mesh surface
//! dips below the ellipsoid, in scaled units).
inline double scaledSagitta(const TriangleMesh& m, double a_m, double b_m, double c_m) {
  const Eigen::Vector3d inv(1.0 / a_m, 1.0 / b_m, 1.0 / c_m);
  double dmin = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p0 = m.vertices_m[t[0]].cwiseProduct(inv);
    const Eigen::Vector3d p1 = m.vertices_m[t[1]].cwiseProduct(inv);
    const Eigen::Vector3d p2 = m.vertices_m[t[2]].cwiseProduct(inv);
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized();
    dmin = std::min(dmin, std::abs(n.dot(p0)));
  }
  return 1.0 - dmin;
}

}  // namespace lnss::shapes::testing
