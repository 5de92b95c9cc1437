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
  // The axes unnormalised: Z = -r, Y = Z x (sun - r), X = Y x Z, so |X| = |Y| |Z| (Y is normal
  // to Z). The angles are ratios of the direction's components D.x, D.y, D.z (D = target - r,
  // any length), here all scaled by |Y|: D.X / |Z|, D.Y, |Y| D.Z / |Z|; the off-boresight
  // angle's sine part is the in-plane component sqrt((D.x)^2 + (D.y)^2) = |z x D|. Three square
  // roots and one division instead of six and twelve (issue 20).
  const Eigen::Vector3d Z = -sat_m, S = sun_m - sat_m, D = target_m - sat_m;
  Eigen::Vector3d Y = Z.cross(S);
  // Sun on the boresight line (noon/midnight turn): any y normal to z will do.
  if (Y.squaredNorm() < 1e-20 * Z.squaredNorm() * S.squaredNorm()) Y = Z.unitOrthogonal();
  const Eigen::Vector3d X = Y.cross(Z);
  const double inv_z = 1.0 / Z.norm();
  const double dx = D.dot(X) * inv_z, dy = D.dot(Y), dz = D.dot(Z) * inv_z * Y.norm();
  BodyAngles a;
  a.off_boresight_rad = fastAtan2(std::sqrt(dx * dx + dy * dy), dz);
  double az = fastAtan2(dy, dx);
  if (az < 0) az += units::kTwoPi;
  a.azimuth_rad = az;
  return a;
}

}  // namespace lnss::link
