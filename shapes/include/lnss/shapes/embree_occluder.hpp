// lnss/shapes/embree_occluder.hpp — line-of-sight occlusion by Earth and Moon triangle meshes
// with Embree 3, behind the one Occluder interface. The fast engine for real terrain.
//
// Concept: each body mesh (body-fixed, body-centred, metres) lives in its own Embree scene.
// Per epoch each body is posed (BodyPose); instead of an Embree instance transform (float), the
// inverse pose is applied to the segment in double, so Embree only ever sees body-frame
// coordinates. In the default Hybrid mode every segment is first decided, in double, against
// two spheres that bracket the mesh:
//   r_out = max vertex radius + shell margin  -> the segment misses it: clear for that body;
//   r_in  = min distance of a face plane from the centre - shell margin (the mesh is star-shaped
//           about its centre, so the ball r_in lies inside it) -> the segment enters it: blocked;
// otherwise the segment is clipped (in double) to the r_out ball and only that piece, whose
// coordinates are of body size, is cast with rtcOccluded1M (tnear = 0, tfar = 1 on the clipped
// direction vector; endpoint margins applied when an endpoint lies inside the shell). Most
// segments of a GPS -> lunar-orbit workload never reach Embree.
// Mode EmbreeOnly skips the shell tests and casts the whole body-frame segment (for
// cross-checks and the benchmark; float error then grows with the endpoint distance).
//
// Float error budget (Hybrid; float has 24 bits, ulp(x) = 2^-23 |x| rounded to a power of 2):
//   vertex rounding   <= sqrt(3)/2 ulp(r):   Earth (r < 6.4e6 m, ulp 0.5 m) 0.43 m, Moon
//                                            (r < 2.1e6 m, ulp 0.125-0.25 m) <= 0.22 m;
//   ray origin (on the r_out sphere) the same; ray direction (clip chord <= ~1100 km for
//   Earth-grazing rays) 2^-24 * chord = 0.07 m; Embree's float edge tests ~ 1 ulp(r).
//   Total worst case ~1.5 m (Earth), ~0.6 m (Moon). Kilometres would not help: float precision
//   is relative. So, in Hybrid mode, the float answer is only taken where it cannot be wrong:
//   the clipped piece is cast against the mesh offset outward by the body's band (`exact_band_m`
//   4 m for the Earth, `moon_exact_band_m` 1.6 m for the Moon: 2.7x each budget; vertex
//   normals) — a miss is clear — and, if hit, against the mesh offset inward by the same — a
//   hit is blocked; a line hitting the outer but not the inner offset passes within the band of
//   the true surface and is decided exactly (CGAL AABB tree, exact predicates, on the double
//   mesh and segment; built with the scenes). Such lines are rare (54 of the 1 000 000
//   limb-biased segments of test_shapes_terrain), so the hybrid answer equals the exact one at
//   the cost of a second cast for the few grazing rays.
//   The shell margin (1 m default) keeps the bracketing spheres conservative.
//   EmbreeOnly: origin up to 4.2e8 m away (ulp 32 m): errors ~ 4 * 2^-23 * |endpoint| ~ 200 m.
//
// Robust mode: ON by default (RTC_SCENE_FLAG_ROBUST). Visibility is a yes/no answer and a ray
// slipping through a shared edge of a closed mesh would read "clear" behind a mountain; robust
// traversal keeps the watertight edge tests at shared edges. Its cost (a few % of traversal)
// only applies to the few segments that reach Embree in Hybrid mode.
//
// Endpoint margin and inside points: as AnalyticOccluder (first/last 1 mm ignored). A segment
// lying entirely inside a mesh, without crossing its surface, reads clear in Embree (it has no
// point-in-mesh test); Hybrid catches it when it enters the r_in ball.
// Light time: none; the segment is geometric at one epoch (the caller may pose bodies at the
// retarded time, ~1.3 s over the Earth-Moon distance).
// Threading: batches run tbb::parallel_for over segments inside a task_arena of `threads`.
//
//   EmbreeOccluder occ(earth_mesh, moon_mesh, EmbreeOccluderSettings{});
//   occ.setPoses(earth_pose, moon_pose);
//   occ.occluded(segments, blockers);   // blockers[i] == Blocker::None: clear
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "lnss/shapes/analytic_occluder.hpp"  // EpochPoses, kEndpointMargin_m
#include "lnss/shapes/mesh.hpp"
#include "lnss/shapes/occluder.hpp"

namespace lnss::shapes {

enum class EmbreeMode : std::uint8_t {
  Hybrid,     //!< double-precision shell tests, Embree on the clipped grazing piece only
  EmbreeOnly  //!< whole segment (body frame) cast with Embree, no shell tests
};

struct EmbreeOccluderSettings {
  EmbreeMode mode = EmbreeMode::Hybrid;
  bool robust = true;                            //!< RTC_SCENE_FLAG_ROBUST (see header)
  double shell_margin_m = 1.0;                   //!< widens the r_in/r_out bracket [m]
  double endpoint_margin_m = kEndpointMargin_m;  //!< [m]
  int threads = 0;                               //!< TBB worker limit (0 = all cores)
  //! Hybrid only: lines within this distance of the surface are decided exactly in double
  //! (CGAL) instead of by Embree's float tests (0: off, the float answer stands). One band
  //! per body, each 2.7x its float error budget (above): Earth 4 m, Moon 1.6 m.
  double exact_band_m = 4.0;                     //!< [m] the Earth's band
  double moon_exact_band_m = 1.6;                //!< [m] the Moon's band (used when exact_band_m > 0)
  void validate() const;                         //!< throws InputError listing every problem
};

//! Counters of the last batch (how many segments Embree actually saw).
struct EmbreeBatchStats {
  std::uint64_t segments = 0;
  std::uint64_t rays_cast = 0;
  std::uint64_t exact_tests = 0;  //!< lines decided by the exact double test (cumulative)
};

class EmbreeOccluder final : public Occluder {
 public:
  //! Builds and commits both scenes; throws InputError on an empty / degenerate mesh and
  //! lnss::Error on an Embree error.
  EmbreeOccluder(const TriangleMesh& earth, const TriangleMesh& moon,
                 EmbreeOccluderSettings settings);
  ~EmbreeOccluder() override;
  EmbreeOccluder(EmbreeOccluder&&) noexcept;
  EmbreeOccluder& operator=(EmbreeOccluder&&) noexcept;

  void setPoses(const BodyPose& earth, const BodyPose& moon) override;
  void occluded(std::span<const Segment> segs, std::span<Blocker> out) const override;
  std::string_view name() const override;
  //! Hybrid mode: the r_in / r_out shells it tests before casting; EmbreeOnly casts everything.
  std::optional<BoundingShells> shells() const override;

  //! Many epochs in one batch: segs[i] is posed by poses[pose_index[i]].
  void occludedPosed(std::span<const Segment> segs, std::span<const std::uint32_t> pose_index,
                     std::span<const EpochPoses> poses, std::span<Blocker> out) const override;

  EmbreeBatchStats lastStats() const;
  double earthInnerRadius_m() const;  //!< r_in of the Earth mesh [m]
  double earthOuterRadius_m() const;  //!< r_out of the Earth mesh [m]
  double moonInnerRadius_m() const;   //!< [m]
  double moonOuterRadius_m() const;   //!< [m]

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  EpochPoses poses_;
};

}  // namespace lnss::shapes
