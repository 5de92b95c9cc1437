#include "lnss/link/attitude.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "lnss/core/units.hpp"

namespace lnss::link {

double offBoresight(const Eigen::Vector3d& boresight, const Eigen::Vector3d& d) {
  // atan2 of cross and dot: accurate near 0 and pi, unlike acos of the dot product.
  return std::atan2(boresight.cross(d).norm(), boresight.dot(d));
}

BodyAngles gpsBodyAngles(const Eigen::Vector3d& sat_m, const Eigen::Vector3d& sun_m, const Eigen::Vector3d& target_m) {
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
  double az = std::atan2(d.dot(y), d.dot(x));
  if (az < 0) az += units::kTwoPi;
  a.azimuth_rad = az;
  return a;
}

}  // namespace lnss::link
