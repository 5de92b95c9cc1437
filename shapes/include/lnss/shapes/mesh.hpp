// lnss/shapes/mesh.hpp — a closed triangle mesh of a body, in that body's own fixed frame.
//
// Conventions: vertices in metres, body-centred and body-fixed (ITRF for the Earth, MoonME or
// MoonPA for the Moon: `frame` says which); triangles index vertices counter-clockwise seen from
// outside (outward normals). Plain data: builders (ellipsoid, sphere, DEM, assimp import) fill it,
// CGAL checks and repairs it, occluders read it. No Embree or CGAL type appears here.
//
//   TriangleMesh earth = tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, 64, FrameId::ITRF);
//   double r_max = earth.maxRadius_m();
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lnss/frames/frames.hpp"

namespace lnss::shapes {

struct TriangleMesh {
  std::string name;                      //!< for messages ("WGS84 ellipsoid", file name...)
  FrameId frame = FrameId::ITRF;         //!< the body-fixed frame of the vertices
  std::vector<Eigen::Vector3d> vertices_m;            //!< [m]
  std::vector<std::array<std::uint32_t, 3>> triangles;  //!< CCW from outside

  std::size_t size() const { return triangles.size(); }
  double minRadius_m() const;  //!< smallest vertex distance from the origin [m]
  double maxRadius_m() const;  //!< largest vertex distance from the origin [m]
};

}  // namespace lnss::shapes
