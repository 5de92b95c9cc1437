// lnss/link/attitude.hpp — GPS satellite body frame (nominal yaw steering) and the angles of a
// line of sight in it.
//
// Nominal GPS attitude (yaw steering; Bar-Sever 1996, IGS convention): +z toward the Earth's
// centre (antenna boresight), +y = z x s (s the direction to the Sun) normal to the Sun-Earth-
// satellite plane, +x = y x z completing the frame, on the Sun's side. The off-boresight angle
// of a direction d is the angle to +z; its azimuth is atan2(d.y, d.x), from +x toward +y.
#pragma once

#include <Eigen/Core>

namespace lnss::link {

struct BodyAngles {
  double off_boresight_rad = 0.0;
  double azimuth_rad = 0.0;  //!< in [0, 2 pi)
};

//! Angles of the direction sat -> target in the yaw-steered frame of a satellite at `sat_m`
//! (Earth-centred), with the Sun at `sun_m` (Earth-centred, same axes).
BodyAngles gpsBodyAngles(const Eigen::Vector3d& sat_m, const Eigen::Vector3d& sun_m,
                         const Eigen::Vector3d& target_m);

//! Angle between the boresight direction and the direction to a target [rad].
double offBoresight(const Eigen::Vector3d& boresight, const Eigen::Vector3d& direction);

}  // namespace lnss::link
