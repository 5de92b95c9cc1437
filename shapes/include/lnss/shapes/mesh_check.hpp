// lnss/shapes/mesh_check.hpp — CGAL validation, repair and simplification of body meshes.
//
// Concept: no mesh reaches an occluder unchecked. `checkMesh` verifies, in this order:
//   1. not empty, below kMaxMeshTriangles, every vertex finite                     (refuse)
//   2. indices in range; degenerate faces (repeated index, or three collinear
//      vertices by CGAL's exact predicate)                          (repair: remove them)
//   3. manifold + consistently oriented (CGAL orient_polygon_soup)  (repair: flip faces,
//      duplicate non-manifold vertices)
//   4. closed: no border edge                                                      (refuse)
//   5. no self-intersection (PMP::does_self_intersect)                              (refuse)
//   6. outward orientation (PMP::orient_to_bound_a_volume)          (repair: reverse)
//   7. scale: if a body radius is declared, the mean vertex radius must be within
//      [0.8, 1.25] of it (a Moon mesh in km is 1000x too small: refused as such)   (refuse)
// With repair == false, anything that would be repaired is refused instead. A refusal throws
// lnss::InputError(mesh.name, 0, <check>, <what was expected>); every repair made is listed in
// the report (and the mesh is modified in place). CGAL types stay in mesh_check.cpp (and
// cgal_occluder.cpp).
//
// Conventions: metres; enclosed volume from the divergence theorem (sum of signed tetrahedra
// against the origin), positive for an outward closed mesh.
//
//   MeshReport r = checkMesh(moon, true, constants::kMoonMeanRadius_m);
//   for (const std::string& fix : r.repairs) log(fix);
//   TriangleMesh lod = simplify(moon, 20000);
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lnss/shapes/mesh.hpp"

namespace lnss::shapes {

inline constexpr std::size_t kMaxMeshTriangles = 50'000'000;  //!< larger meshes are refused

struct MeshReport {
  std::vector<std::string> repairs;  //!< one line per repair made (empty: the mesh was clean)
  std::size_t vertices = 0;          //!< after repair
  std::size_t triangles = 0;         //!< after repair
  double min_radius_m = 0.0;         //!< [m]
  double max_radius_m = 0.0;         //!< [m]
  double mean_radius_m = 0.0;        //!< [m] mean vertex distance from the origin
  double volume_m3 = 0.0;            //!< [m^3] enclosed volume
  double area_m2 = 0.0;              //!< [m^2] surface area
  std::string summary() const;       //!< one human-readable paragraph
};

//! Checks (and with `repair`, fixes) `mesh` in place; throws InputError on refusal.
//! body_radius_m > 0 enables the scale check against that declared radius [m].
MeshReport checkMesh(TriangleMesh& mesh, bool repair, double body_radius_m = 0.0);

//! Enclosed volume [m^3] (signed, divergence theorem), no checks.
double enclosedVolume_m3(const TriangleMesh& mesh);

//! Edge-collapse simplification (CGAL Surface_mesh_simplification, Lindstrom–Turk placement,
//! collapses that would flip a face normal rejected) down to about target_triangles, then re-checked with checkMesh(repair = true): throws
//! InputError if the result cannot be made valid. The input must pass checkMesh.
TriangleMesh simplify(const TriangleMesh& mesh, std::size_t target_triangles);

}  // namespace lnss::shapes
