// lnss/shapes/cgal_occluder.hpp — the reference line-of-sight engine: one CGAL AABB tree per
// body mesh, exact predicates (Epick kernel), speed secondary.
//
// Concept: each body mesh is checked (checkMesh, no repair: give it a clean mesh) and its AABB
// tree built once in its own body-fixed frame. A query segment (common frame) is mapped into the
// body frame in double, x_body = Rᵀ (x_common − t), shortened by `endpoint_margin_m` at each end
// (so an antenna lying exactly on the surface does not block itself), and tested with
// do_intersect against the tree; independently, an endpoint strictly inside the closed mesh
// (Side_of_triangle_mesh) blocks. The Earth is tested before the Moon.
//
//   CgalAabbOccluder cgal(tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, 6, FrameId::ITRF),
//                         tessellateSphere(constants::kMoonMeanRadius_m, 6, FrameId::MoonME));
//   cgal.setPoses(earth_pose, moon_pose);
//   cgal.occluded(segs, out);
#pragma once

#include <memory>

#include "lnss/shapes/mesh.hpp"
#include "lnss/shapes/occluder.hpp"

namespace lnss::shapes {

/*! One body mesh's exact segment test, in the body frame: does the segment a -> b (shortened
 *  by `margin_m` at each end) cross the mesh, or has an endpoint strictly inside it? CGAL AABB
 *  tree, Epick (exact predicates on the double input). Also the exact fallback of the Embree
 *  engine for the rare lines that pass within its float error of a surface. */
class CgalSegmentTester {
 public:
  //! Builds the tree; with `check`, throws InputError if the mesh fails checkMesh(repair = false).
  explicit CgalSegmentTester(const TriangleMesh& mesh, bool check = true);
  ~CgalSegmentTester();
  CgalSegmentTester(CgalSegmentTester&&) noexcept;
  CgalSegmentTester& operator=(CgalSegmentTester&&) noexcept;
  //! `clip` (default): the tree is asked only about the chord inside the vertices' bounding
  //! sphere (+1 m), which no part of the mesh lies outside; false asks about the whole segment
  //! (the same answer, slower: kept as the test oracle).
  bool blocks(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, double margin_m, bool clip = true) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class CgalAabbOccluder final : public Occluder {
 public:
  //! Builds both trees; throws InputError if a mesh fails checkMesh(repair = false).
  CgalAabbOccluder(TriangleMesh earth, TriangleMesh moon, double endpoint_margin_m = 1e-3);
  ~CgalAabbOccluder() override;
  CgalAabbOccluder(CgalAabbOccluder&&) noexcept;
  CgalAabbOccluder& operator=(CgalAabbOccluder&&) noexcept;

  void setPoses(const BodyPose& earth, const BodyPose& moon) override;
  void occluded(std::span<const Segment> segs, std::span<Blocker> out) const override;
  void occludedPosed(std::span<const Segment> segs, std::span<const std::uint32_t> pose_index,
                     std::span<const EpochPoses> poses, std::span<Blocker> out) const override;
  std::string_view name() const override { return "cgal-aabb"; }

 private:
  struct Body;
  std::unique_ptr<Body> earth_;
  std::unique_ptr<Body> moon_;
  double margin_m_;  //!< [m]
};

}  // namespace lnss::shapes
