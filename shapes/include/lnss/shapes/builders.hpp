// lnss/shapes/builders.hpp — analytic body meshes: the WGS84 ellipsoid (optionally inflated by a
// grazing altitude) and the IAU mean lunar sphere, as closed triangle meshes.
//
// Concept: both start from an icosahedron whose faces are split `level` times (each split turns a
// triangle into four, new vertices at edge midpoints, shared between neighbours), so the mesh has
// 20·4^level triangles, 10·4^level + 2 vertices, no pole fan and no longitude seam: it is closed
// and watertight by construction. Sphere: the vertices are pushed to the radius. Ellipsoid: a unit
// direction u maps to (a·u_x, a·u_y, b·u_z), a point exactly on the ellipsoid; `inflate_m` then
// moves each vertex along its geodetic normal (the offset surface at that altitude, not an
// ellipsoid with a+h, b+h).
//
// Conventions: metres, body-centred body-fixed (`frame`), triangles counter-clockwise seen from
// outside. Every vertex lies on the surface, so the mesh is inscribed: chords cut inside by at
// most the sagitta ≈ R·θ²/8 of the longest edge angle θ (level 6 on the Earth: ≈ 0.25 km; level 7:
// ≈ 60 m). Level 0..9 accepted (level 9: 5.2 M triangles); others throw InputError.
//
//   TriangleMesh earth = tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, 7, FrameId::ITRF);
//   TriangleMesh moon  = tessellateSphere(constants::kMoonMeanRadius_m, 6, FrameId::MoonME);
#pragma once

#include "lnss/core/constants.hpp"
#include "lnss/shapes/mesh.hpp"

namespace lnss::shapes {

//! Ellipsoid of revolution (equatorial a_m, polar b_m, symmetry axis z), icosahedral `level`.
TriangleMesh tessellateEllipsoid(double a_m, double b_m, int level, FrameId frame,
                                 double inflate_m = 0.0);

//! Sphere of radius_m (icosphere, 20·4^level triangles).
TriangleMesh tessellateSphere(double radius_m, int level, FrameId frame);

}  // namespace lnss::shapes
