#include "lnss/shapes/mesh.hpp"

#include <algorithm>
#include <limits>

namespace lnss::shapes {

double TriangleMesh::minRadius_m() const {
  double r = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : vertices_m) r = std::min(r, v.norm());
  return r;
}

double TriangleMesh::maxRadius_m() const {
  double r = 0.0;
  for (const Eigen::Vector3d& v : vertices_m) r = std::max(r, v.norm());
  return r;
}

}  // namespace lnss::shapes
