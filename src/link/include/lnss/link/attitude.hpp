// lnss/link/attitude.hpp — GPS satellite body frame (nominal yaw steering) and the angles of a
// line of sight in it.
//
// Nominal GPS attitude (yaw steering; Bar-Sever 1996, IGS convention): +z toward the Earth's
// centre (antenna boresight), +y = z x s (s the direction to the Sun) normal to the Sun-Earth-
// satellite plane, +x = y x z completing the frame, on the Sun's side. The off-boresight angle
// of a direction d is the angle to +z; its azimuth is atan2(d.y, d.x), from +x toward +y.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lnss/core/fast_atan2.hpp"
#include "lnss/core/units.hpp"

namespace lnss::link {

struct BodyAngles {
  double off_boresight_rad = 0.0;
  double azimuth_rad = 0.0;  //!< in [0, 2 pi)
};

//! Angle between the boresight direction and the direction to a target [rad].
inline double offBoresight(const Eigen::Vector3d& boresight, const Eigen::Vector3d& direction) {
  // atan2 of cross and dot: accurate near 0 and pi, unlike acos of the dot product. Inline,
  // with fastAtan2: the visibility kernel takes two per line of sight.
  return fastAtan2(boresight.cross(direction).norm(), boresight.dot(direction));
}

//! Angles of the direction sat -> target in the yaw-steered frame of a satellite at `sat_m`
//! (Earth-centred), with the Sun at `sun_m` (Earth-centred, same axes).
inline BodyAngles gpsBodyAngles(const Eigen::Vector3d& sat_m, const Eigen::Vector3d& sun_m,
                                const Eigen::Vector3d& target_m) {
  const Eigen::Vector3d z = -sat_m.normalized();
  const Eigen::Vector3d s = (sun_m - sat_m).normalized();
  Eigen::Vector3d y = z.cross(s);
  // Sun on the boresight line (noon/midnight turn): any y normal to z will do.
  if (y.squaredNorm() < 1e-20) y = z.unitOrthogonal();
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  const Eigen::Vector3d d = (target_m - sat_m).normalized();
  BodyAngles a;
  a.off_boresight_rad = offBoresight(z, d);
  double az = fastAtan2(d.dot(y), d.dot(x));
  if (az < 0) az += units::kTwoPi;
  a.azimuth_rad = az;
  return a;
}

}  // namespace lnss::link
