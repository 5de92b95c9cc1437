// CGAL AABB-tree reference occluder (see cgal_occluder.hpp).
#include "lnss/shapes/cgal_occluder.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "lnss/core/error.hpp"
#include "lnss/shapes/mesh_check.hpp"
#include "lnss/shapes/segment_clip.hpp"

namespace lnss::shapes {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using Inside = CGAL::Side_of_triangle_mesh<SurfaceMesh, K, CGAL::Default, Tree>;
}  // namespace

struct CgalSegmentTester::Impl {
  SurfaceMesh mesh;
  std::optional<Tree> tree;
  std::optional<Inside> inside;
  double r_max_m = 0.0;  //!< [m] the largest vertex distance from the body centre
};

CgalSegmentTester::CgalSegmentTester(const TriangleMesh& m, bool check) : impl_(std::make_unique<Impl>()) {
  if (check) {
    TriangleMesh copy = m;  // checkMesh takes a mutable mesh (it repairs when asked); here it only reads
    checkMesh(copy, false);
  }
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(m.vertices_m.size());
  for (const Eigen::Vector3d& p : m.vertices_m) v.push_back(impl_->mesh.add_vertex({p.x(), p.y(), p.z()}));
  impl_->r_max_m = m.maxRadius_m();
  for (const auto& t : m.triangles) {
    if (impl_->mesh.add_face(v[t[0]], v[t[1]], v[t[2]]) == SurfaceMesh::null_face()) {
      throw InputError(m.name, 0, "triangles", "a valid halfedge mesh");
    }
  }
  impl_->tree.emplace(faces(impl_->mesh).first, faces(impl_->mesh).second, impl_->mesh);
  // Built here, not by the first query (CGAL builds lazily, under a lock): a tester is set up
  // with its occluder, and the first timeline should not pay for it.
  impl_->tree->build();
  impl_->inside.emplace(*impl_->tree);
}
CgalSegmentTester::~CgalSegmentTester() = default;
CgalSegmentTester::CgalSegmentTester(CgalSegmentTester&&) noexcept = default;
CgalSegmentTester& CgalSegmentTester::operator=(CgalSegmentTester&&) noexcept = default;

bool CgalSegmentTester::blocks(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin_m, bool clip) const {
  // An end outside the vertices' bounding sphere (every GPS and LNSS position) is outside the
  // mesh: no ray-parity test needed for it.
  const auto inside = [&](const Eigen::Vector3d& p) {
    return p.norm() <= impl_->r_max_m && (*impl_->inside)(K::Point_3(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE;
  };
  if (inside(a) || inside(b)) return true;
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm(), len = std::sqrt(dd);
  if (len <= 2.0 * margin_m) return false;
  if (!clip) {
    const Eigen::Vector3d u = d / len;
    const Eigen::Vector3d a2 = a + margin_m * u, b2 = b - margin_m * u;
    return impl_->tree->do_intersect(K::Segment_3({a2.x(), a2.y(), a2.z()}, {b2.x(), b2.y(), b2.z()}));
  }
  // Only the piece inside the vertices' bounding sphere (+1 m) can meet the mesh: the tree is
  // asked about that chord (tens of km for a grazing line), not the whole segment, whose long
  // path through the root boxes costs most of a query. The ends' margins still apply.
  const double m = margin_m / len;
  const std::optional<Chord> c = clipSegmentToBall(a, d, impl_->r_max_m + 1.0, m, 1.0 - m);
  if (!c) return false;
  const Eigen::Vector3d a2 = a + c->t0 * d, b2 = a + c->t1 * d;
  return impl_->tree->do_intersect(K::Segment_3({a2.x(), a2.y(), a2.z()}, {b2.x(), b2.y(), b2.z()}));
}

struct CgalAabbOccluder::Body {
  CgalSegmentTester tester;
  BodyPose pose;

  explicit Body(TriangleMesh m) : tester(m) {}

  bool blocks(const Segment& s, double margin_m) const { return blocks(s, pose, margin_m); }
  bool blocks(const Segment& s, const BodyPose& p, double margin_m) const {
    return tester.blocks(p.rotation.transpose() * (s.from_m - p.translation_m),
                         p.rotation.transpose() * (s.to_m - p.translation_m), margin_m);
  }
};

CgalAabbOccluder::CgalAabbOccluder(TriangleMesh earth, TriangleMesh moon, double endpoint_margin_m)
    : earth_(std::make_unique<Body>(std::move(earth))),
      moon_(std::make_unique<Body>(std::move(moon))),
      margin_m_(endpoint_margin_m) {}
CgalAabbOccluder::~CgalAabbOccluder() = default;
CgalAabbOccluder::CgalAabbOccluder(CgalAabbOccluder&&) noexcept = default;
CgalAabbOccluder& CgalAabbOccluder::operator=(CgalAabbOccluder&&) noexcept = default;

void CgalAabbOccluder::setPoses(const BodyPose& earth, const BodyPose& moon) {
  earth_->pose = earth;
  moon_->pose = moon;
}

void CgalAabbOccluder::occluded(std::span<const Segment> segs, std::span<Blocker> out) const {
  if (out.size() != segs.size()) {
    throw std::invalid_argument("CgalAabbOccluder::occluded: out.size() != segs.size()");
  }
  // Const AABB-tree queries are thread-safe: a reference may as well use the cores.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segs.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      out[i] = earth_->blocks(segs[i], margin_m_)  ? Blocker::Earth
               : moon_->blocks(segs[i], margin_m_) ? Blocker::Moon
                                                   : Blocker::None;
  });
}

void CgalAabbOccluder::occludedPosed(std::span<const Segment> segs, std::span<const std::uint32_t> pose_index,
                                     std::span<const EpochPoses> poses, std::span<Blocker> out) const {
  if (out.size() != segs.size() || pose_index.size() != segs.size())
    throw std::invalid_argument("CgalAabbOccluder::occludedPosed: out, pose_index and segs differ in size");
  for (std::uint32_t k : pose_index)
    if (k >= poses.size()) throw std::out_of_range("CgalAabbOccluder::occludedPosed: pose_index");
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segs.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const EpochPoses& p = poses[pose_index[i]];
      out[i] = earth_->blocks(segs[i], p.earth, margin_m_)  ? Blocker::Earth
               : moon_->blocks(segs[i], p.moon, margin_m_) ? Blocker::Moon
                                                           : Blocker::None;
    }
  });
}

}  // namespace lnss::shapes
