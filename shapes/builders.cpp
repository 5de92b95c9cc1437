#include "lnss/shapes/builders.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <unordered_map>

#include "lnss/core/error.hpp"

namespace lnss::shapes {
namespace {

//! Unit icosphere: vertices on the unit sphere, triangles CCW from outside.
TriangleMesh unitIcosphere(int level, const char* who) {
  if (level < 0 || level > 9) {
    throw InputError(who, 0, "level", "an icosphere level in 0..9", "got " + std::to_string(level));
  }
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.vertices_m = {{-1, p, 0}, {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                  {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
  for (Eigen::Vector3d& v : m.vertices_m) v.normalize();
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::unordered_map<std::uint64_t, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t i, std::uint32_t j) {
      const std::uint64_t key = (std::uint64_t{std::min(i, j)} << 32) | std::max(i, j);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const auto k = static_cast<std::uint32_t>(m.vertices_m.size());
      m.vertices_m.push_back((m.vertices_m[i] + m.vertices_m[j]).normalized());
      mid.emplace(key, k);
      return k;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    next.reserve(m.triangles.size() * 4);
    for (const auto& t : m.triangles) {
      const std::uint32_t a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]),
                          c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  return m;
}

}  // namespace

TriangleMesh tessellateEllipsoid(double a_m, double b_m, int level, FrameId frame,
                                 double inflate_m) {
  if (!(a_m > 0.0) || !(b_m > 0.0) || !std::isfinite(a_m) || !std::isfinite(b_m)) {
    throw InputError("ellipsoid", 0, "a_m/b_m", "finite positive semi-axes [m]");
  }
  if (!std::isfinite(inflate_m) || inflate_m < -0.5 * std::min(a_m, b_m)) {
    throw InputError("ellipsoid", 0, "inflate_m", "a finite altitude > -min(a, b)/2 [m]");
  }
  TriangleMesh m = unitIcosphere(level, "ellipsoid");
  for (Eigen::Vector3d& v : m.vertices_m) {
    const Eigen::Vector3d p_m(a_m * v.x(), a_m * v.y(), b_m * v.z());
    // Outward normal of x²/a² + y²/a² + z²/b² = 1 is the gradient (x/a², y/a², z/b²).
    const Eigen::Vector3d n =
        Eigen::Vector3d(p_m.x() / (a_m * a_m), p_m.y() / (a_m * a_m), p_m.z() / (b_m * b_m))
            .normalized();
    v = p_m + inflate_m * n;
  }
  m.frame = frame;
  m.name = "ellipsoid a=" + std::to_string(a_m) + " m b=" + std::to_string(b_m) +
           " m inflate=" + std::to_string(inflate_m) + " m level " + std::to_string(level);
  return m;
}

TriangleMesh tessellateSphere(double radius_m, int level, FrameId frame) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw InputError("sphere", 0, "radius_m", "a finite positive radius [m]");
  }
  TriangleMesh m = unitIcosphere(level, "sphere");
  for (Eigen::Vector3d& v : m.vertices_m) v *= radius_m;
  m.frame = frame;
  m.name = "sphere r=" + std::to_string(radius_m) + " m level " + std::to_string(level);
  return m;
}

}  // namespace lnss::shapes
