// lnss/shapes/occluder.hpp — "is this segment blocked, and by what": one narrow interface.
//
// Three engines implement it and are cross-checked on the same segments: the analytic one
// (spheres / ellipsoids in double), a CGAL AABB tree (reference) and Embree (fast path, with
// double-precision bounding-shell pre-tests). Segments are in one common frame (GCRF by
// default: the caller poses bodies through the frames module), metres; the segment is the
// straight line from `from_m` (GPS antenna) to `to_m` (LNSS antenna), endpoints excluded
// within a small margin (a body that contains an endpoint blocks it).
//
//   std::vector<Segment> segs = ...;            // GPS -> LNSS at one epoch
//   std::vector<Blocker> out(segs.size());
//   occluder.occluded(segs, out);               // out[i] == Blocker::None: clear
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace lnss::shapes {

struct Segment {
  Eigen::Vector3d from_m;  //!< [m]
  Eigen::Vector3d to_m;    //!< [m]
};

//! What blocks a segment (the first body found; Earth is tested before the Moon).
enum class Blocker : std::uint8_t { None = 0, Earth = 1, Moon = 2 };
std::string_view toString(Blocker b);

//! A body's pose in the common frame at one epoch: x_common = R * x_body + t.
struct BodyPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  //!< body-fixed -> common
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  //!< body centre in the common frame [m]
};

//! One epoch's poses (for batches that span several epochs).
struct EpochPoses {
  BodyPose earth;
  BodyPose moon;
};

//! An engine's bounding shells of both bodies about their pose centres (segment_clip.hpp's
//! shellVerdict with these radii and margin decides every segment the engine does not cast):
//! the test a caller may run itself, by distance alone, before batching the rest.
struct BoundingShells {
  double earth_in_m = 0.0, earth_out_m = 0.0;  //!< [m]
  double moon_in_m = 0.0, moon_out_m = 0.0;    //!< [m]
  double endpoint_margin_m = 0.0;              //!< [m]
};

class Occluder {
 public:
  virtual ~Occluder() = default;
  //! Poses of Earth and Moon for the following queries (one epoch).
  virtual void setPoses(const BodyPose& earth, const BodyPose& moon) = 0;
  //! out[i] = the body blocking segs[i] (None if clear). out.size() == segs.size().
  virtual void occluded(std::span<const Segment> segs, std::span<Blocker> out) const = 0;
  //! Many epochs in one batch, without touching the poses set above (thread-safe):
  //! segs[i] is posed by poses[pose_index[i]].
  virtual void occludedPosed(std::span<const Segment> segs, std::span<const std::uint32_t> pose_index,
                             std::span<const EpochPoses> poses, std::span<Blocker> out) const = 0;
  virtual std::string_view name() const = 0;
  //! The shells this engine tests first, if it has such a test (nullopt: send every segment).
  virtual std::optional<BoundingShells> shells() const { return std::nullopt; }
};

}  // namespace lnss::shapes
