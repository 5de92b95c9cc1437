// CGAL checks, repairs and simplification of TriangleMesh (the only translation unit with CGAL's
// Polygon_mesh_processing; see mesh_check.hpp for the order of the checks).
#include "lnss/shapes/mesh_check.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/boost/graph/helpers.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <sstream>

#include "lnss/core/error.hpp"

namespace lnss::shapes {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
using Polygon = std::array<std::size_t, 3>;

[[noreturn]] void refuse(const TriangleMesh& m, const std::string& field, const std::string& expected,
                         const std::string& detail = {}) {
  throw InputError(m.name.empty() ? std::string("mesh") : m.name, 0, field, expected, detail);
}

Eigen::Vector3d normalOf(const std::vector<Point>& p, const Polygon& t) {
  auto v = [&](std::size_t i) { return Eigen::Vector3d(p[i].x(), p[i].y(), p[i].z()); };
  return (v(t[1]) - v(t[0])).cross(v(t[2]) - v(t[0]));
}

std::size_t countFlips(const std::vector<Point>& pts, const std::vector<Polygon>& before,
                       const std::vector<Polygon>& after) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < before.size() && i < after.size(); ++i) {
    if (normalOf(pts, before[i]).dot(normalOf(pts, after[i])) < 0.0) ++n;
  }
  return n;
}

void fromSurfaceMesh(const SurfaceMesh& sm, TriangleMesh& out) {
  out.vertices_m.clear();
  out.triangles.clear();
  std::vector<std::uint32_t> index(sm.number_of_vertices() + sm.number_of_removed_vertices(), 0);
  for (SurfaceMesh::Vertex_index v : sm.vertices()) {
    index[v.idx()] = static_cast<std::uint32_t>(out.vertices_m.size());
    const Point& p = sm.point(v);
    out.vertices_m.emplace_back(p.x(), p.y(), p.z());
  }
  for (SurfaceMesh::Face_index f : sm.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) t[k] = index[v.idx()];
      ++k;
    }
    out.triangles.push_back(t);
  }
}

}  // namespace

double enclosedVolume_m3(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles) {
    v += mesh.vertices_m[t[0]].dot(mesh.vertices_m[t[1]].cross(mesh.vertices_m[t[2]]));
  }
  return v / 6.0;
}

std::string MeshReport::summary() const {
  std::ostringstream s;
  s << vertices << " vertices, " << triangles << " triangles, radius " << min_radius_m << ".."
    << max_radius_m << " m (mean " << mean_radius_m << " m), volume " << volume_m3 << " m^3, area "
    << area_m2 << " m^2; ";
  if (repairs.empty()) {
    s << "no repair needed";
  } else {
    s << repairs.size() << " repair(s):";
    for (const std::string& r : repairs) s << " [" << r << "]";
  }
  return s.str();
}

MeshReport checkMesh(TriangleMesh& mesh, bool repair, double body_radius_m) {
  MeshReport rep;
  // 1. empty, huge, non-finite.
  if (mesh.triangles.empty() || mesh.vertices_m.empty()) {
    refuse(mesh, "triangles", "a non-empty mesh", "got " + std::to_string(mesh.vertices_m.size()) +
                                                      " vertices and " +
                                                      std::to_string(mesh.triangles.size()) +
                                                      " triangles");
  }
  if (mesh.triangles.size() > kMaxMeshTriangles) {
    refuse(mesh, "triangles", "at most " + std::to_string(kMaxMeshTriangles) + " triangles",
           "got " + std::to_string(mesh.triangles.size()) + "; simplify it first");
  }
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    if (!mesh.vertices_m[i].allFinite()) {
      refuse(mesh, "vertices", "finite vertex coordinates",
             "vertex " + std::to_string(i) + " is NaN or infinite");
    }
  }
  // 2. indices in range, degenerate faces.
  std::vector<Point> pts;
  pts.reserve(mesh.vertices_m.size());
  for (const Eigen::Vector3d& v : mesh.vertices_m) pts.emplace_back(v.x(), v.y(), v.z());
  std::vector<Polygon> polys;
  polys.reserve(mesh.triangles.size());
  std::size_t degenerate = 0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    for (std::uint32_t k : t) {
      if (k >= pts.size()) {
        refuse(mesh, "triangles", "vertex indices < " + std::to_string(pts.size()),
               "triangle " + std::to_string(i) + " uses vertex " + std::to_string(k));
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] ||
        CGAL::collinear(pts[t[0]], pts[t[1]], pts[t[2]])) {
      if (!repair) {
        refuse(mesh, "degenerate faces", "no zero-area triangle",
               "triangle " + std::to_string(i) + " is degenerate (repair = false)");
      }
      ++degenerate;
      continue;
    }
    polys.push_back({t[0], t[1], t[2]});
  }
  if (degenerate > 0) {
    rep.repairs.push_back("removed " + std::to_string(degenerate) + " degenerate face(s)");
  }
  if (polys.empty()) refuse(mesh, "triangles", "at least one non-degenerate triangle");
  // Unreferenced vertices are dropped (they carry no surface); reported.
  {
    std::vector<std::size_t> remap(pts.size(), SIZE_MAX);
    std::vector<Point> used;
    for (Polygon& p : polys) {
      for (std::size_t& k : p) {
        if (remap[k] == SIZE_MAX) {
          remap[k] = used.size();
          used.push_back(pts[k]);
        }
        k = remap[k];
      }
    }
    if (used.size() != pts.size()) {
      rep.repairs.push_back("dropped " + std::to_string(pts.size() - used.size()) +
                            " unreferenced vertex(es)");
    }
    pts = std::move(used);
  }
  // 3. manifold and consistently oriented.
  const std::size_t points_before = pts.size();
  const std::vector<Polygon> polys_before = polys;
  const bool clean = PMP::orient_polygon_soup(pts, polys);
  const std::size_t flips = countFlips(pts, polys_before, polys);
  const std::size_t duplicated = pts.size() - points_before;
  if (!repair && (flips > 0 || duplicated > 0 || !clean)) {
    refuse(mesh, flips > 0 ? "orientation" : "manifold",
           "a manifold, consistently oriented mesh",
           std::to_string(flips) + " face(s) would need flipping and " + std::to_string(duplicated) +
               " non-manifold vertex(es) duplicating (repair = false)");
  }
  if (flips > 0) {
    rep.repairs.push_back("flipped " + std::to_string(flips) +
                          " face(s) to a consistent orientation");
  }
  if (duplicated > 0 || !clean) {
    rep.repairs.push_back("duplicated " + std::to_string(duplicated) +
                          " non-manifold vertex(es) to make the mesh manifold");
  }
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  // 4. closed.
  if (!CGAL::is_closed(sm)) {
    std::size_t border = 0;
    for (SurfaceMesh::Halfedge_index h : sm.halfedges()) {
      if (sm.is_border(h)) ++border;
    }
    refuse(mesh, "closed", "a closed mesh (no border edge)",
           std::to_string(border) + " border edge(s): the mesh has holes" +
               (duplicated > 0 ? " (some opened by the non-manifold repair)" : ""));
  }
  // 5. self-intersections.
  if (PMP::does_self_intersect(sm)) {
    refuse(mesh, "self-intersections", "a mesh without self-intersections",
           "some triangles cross each other; fix the model");
  }
  // 6. outward.
  std::vector<Polygon> polys_mesh;
  auto extract = [&](std::vector<Polygon>& out) {
    out.clear();
    for (SurfaceMesh::Face_index f : sm.faces()) {
      Polygon t{};
      int k = 0;
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++ % 3] = v.idx();
      out.push_back(t);
    }
  };
  extract(polys_mesh);
  PMP::orient_to_bound_a_volume(sm);
  std::vector<Polygon> polys_out;
  extract(polys_out);
  const std::size_t inverted = countFlips(pts, polys_mesh, polys_out);
  if (inverted > 0) {
    if (!repair) {
      refuse(mesh, "orientation", "outward-facing triangles",
             std::to_string(inverted) + " face(s) face inward (repair = false)");
    }
    rep.repairs.push_back("reversed " + std::to_string(inverted) +
                          " inward-facing face(s) to bound a volume");
  }
  fromSurfaceMesh(sm, mesh);
  // 7. statistics and scale.
  rep.vertices = mesh.vertices_m.size();
  rep.triangles = mesh.triangles.size();
  rep.min_radius_m = mesh.minRadius_m();
  rep.max_radius_m = mesh.maxRadius_m();
  double sum = 0.0;
  for (const Eigen::Vector3d& v : mesh.vertices_m) sum += v.norm();
  rep.mean_radius_m = sum / static_cast<double>(mesh.vertices_m.size());
  rep.volume_m3 = enclosedVolume_m3(mesh);
  rep.area_m2 = PMP::area(sm);
  if (body_radius_m > 0.0) {
    const double ratio = rep.mean_radius_m / body_radius_m;
    if (!(ratio >= 0.8 && ratio <= 1.25)) {
      std::string hint;
      if (ratio > 5e-4 && ratio < 2e-3) hint = "; it looks 1000x too small (km instead of m?)";
      if (ratio > 500.0 && ratio < 2000.0) hint = "; it looks 1000x too large (mm instead of m?)";
      std::ostringstream d;
      d << "mean vertex radius " << rep.mean_radius_m << " m vs declared body radius "
        << body_radius_m << " m (ratio " << ratio << ")" << hint;
      refuse(mesh, "scale", "vertex radii within [0.8, 1.25] x the body radius, in metres",
             d.str());
    }
  }
  return rep;
}

TriangleMesh simplify(const TriangleMesh& mesh, std::size_t target_triangles) {
  if (target_triangles < 4) {
    refuse(mesh, "target_triangles", "at least 4 triangles",
           "got " + std::to_string(target_triangles));
  }
  TriangleMesh in = mesh;
  checkMesh(in, false);
  std::vector<Point> pts;
  for (const Eigen::Vector3d& v : in.vertices_m) pts.emplace_back(v.x(), v.y(), v.z());
  std::vector<Polygon> polys;
  for (const auto& t : in.triangles) polys.push_back({t[0], t[1], t[2]});
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, sm);
  // Closed triangle mesh: E = 3F/2, so stopping at 3T/2 edges leaves about T triangles.
  namespace SMS = CGAL::Surface_mesh_simplification;
  SMS::Count_stop_predicate<SurfaceMesh> stop(target_triangles * 3 / 2);
  // The filter rejects collapses that flip a face normal: without it, a 2M-triangle LDEM_4 mesh
  // reduced to 100k came out self-intersecting (refused by the re-check below).
  SMS::edge_collapse(sm, stop, CGAL::parameters::filter(SMS::Bounded_normal_change_filter<>()));
  sm.collect_garbage();
  TriangleMesh out;
  out.name = mesh.name + " (simplified to " + std::to_string(target_triangles) + " triangles)";
  out.frame = mesh.frame;
  fromSurfaceMesh(sm, out);
  checkMesh(out, true);
  return out;
}

}  // namespace lnss::shapes
