// lnss/frames/rotation_table.hpp — a body's attitude sampled once from the FrameService and
// interpolated in a hot loop.
//
// Why: one IAU 2006/2000A ITRF->GCRF rotation costs ~35 us; a 61-day, 60 s visibility run
// needs it at every epoch and at every event-refinement step. The Earth and Moon turn about
// axes that move by < 1e-8 rad per hour, so between nodes one hour apart the rotation is a
// constant-rate turn about a fixed axis, which quaternion slerp reproduces exactly; what is
// left is the axis motion (precession-nutation, libration): measured against the FrameService
// in tests/visibility, 8e-10 rad for the Earth and 2.4e-9 rad for the Moon over a day with
// one-hour nodes (5 mm at the Earth's surface, 4 mm at the Moon's).
//
//   RotationTable earth(frames, FrameId::ITRF, FrameId::GCRF, start, stop, Duration::hours(1));
//   Eigen::Matrix3d R = earth.rotation(t_s);   // t_s: seconds since start
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "lnss/frames/frames.hpp"

namespace lnss {

class RotationTable {
 public:
  //! Samples R(from -> to) on [start, stop] (plus one node beyond) every `step`.
  RotationTable(const FrameService& frames, FrameId from, FrameId to, const Epoch& start, const Epoch& stop,
                const Duration& step);
  //! The rotation at start + t_s (clamped to the sampled span).
  Eigen::Matrix3d rotation(double t_s) const;
  const Epoch& origin() const { return origin_; }

 private:
  Epoch origin_;
  double step_s_;
  std::vector<Eigen::Quaterniond> q_;
};

}  // namespace lnss
