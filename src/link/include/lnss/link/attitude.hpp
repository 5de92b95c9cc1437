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

namespace detail {

//! |b x d| and b . d by components (Eigen's cross and left-to-right sums, so that the lanes
//! of the visibility kernel round exactly as offBoresight does).
inline void crossNormDot(double bx, double by, double bz, double dx, double dy, double dz, double& cross_norm,
                         double& dot) {
  const double cx = by * dz - bz * dy, cy = bz * dx - bx * dz, cz = bx * dy - by * dx;
  cross_norm = std::sqrt(cx * cx + cy * cy + cz * cz);
  dot = bx * dx + by * dy + bz * dz;
}

/*! The yaw-steering angles from the unnormalised axes Z = -r, Y (any vector normal to Z; the
 *  frame's is Z x (s - r)) and X = Y x Z, so |X| = |Y| |Z|. The angles are ratios of the
 *  components of D = t - r (any length) on the axes, here all scaled by |Y|: D.X / |Z|, D.Y,
 *  |Y| D.Z / |Z|; the off-boresight angle's sine part is the in-plane component
 *  sqrt((D.x)^2 + (D.y)^2) = |z x D|. Three square roots and one division where normalised axes
 *  take six and twelve. kChecked: fastAtan2 (std::atan2's conventions for zero or non-finite
 *  pairs); else fastAtan2Regular, and false is returned where a pair is special. */
template <bool kChecked>
inline bool anglesFromAxes(double Zx, double Zy, double Zz, double Yx, double Yy, double Yz, double Dx, double Dy, double Dz,
                           double& off, double& az) {
  const double yy = Yx * Yx + Yy * Yy + Yz * Yz, zz = Zx * Zx + Zy * Zy + Zz * Zz;
  const double Xx = Yy * Zz - Yz * Zy, Xy = Yz * Zx - Yx * Zz, Xz = Yx * Zy - Yy * Zx;
  const double inv_z = 1.0 / std::sqrt(zz);
  const double dx = (Dx * Xx + Dy * Xy + Dz * Xz) * inv_z, dy = Dx * Yx + Dy * Yy + Dz * Yz;
  const double dz = (Dx * Zx + Dy * Zy + Dz * Zz) * inv_z * std::sqrt(yy);
  const double sine = std::sqrt(dx * dx + dy * dy);
  const double a = kChecked ? fastAtan2(dy, dx) : fastAtan2Regular(dy, dx);
  off = kChecked ? fastAtan2(sine, dz) : fastAtan2Regular(sine, dz);
  az = a < 0 ? a + units::kTwoPi : a;
  return kChecked || !(fastAtan2Special(sine, dz) | fastAtan2Special(dy, dx));
}

/*! The yaw-steering angles by components, without a branch (the visibility kernel's lanes): the
 *  satellite r, the Sun s and the target t (Earth-centred), Y = Z x (s - r). Returns false (off,
 *  az unusable) when the Sun lies on the boresight line (Y degenerate) or an atan2 argument pair
 *  is special: gpsBodyAngles then takes the general path. */
inline bool gpsBodyAnglesRegular(double rx, double ry, double rz, double sx, double sy, double sz, double tx, double ty,
                                 double tz, double& off, double& az) {
  const double Zx = -rx, Zy = -ry, Zz = -rz, Sx = sx - rx, Sy = sy - ry, Sz = sz - rz;
  const double Yx = Zy * Sz - Zz * Sy, Yy = Zz * Sx - Zx * Sz, Yz = Zx * Sy - Zy * Sx;
  const double yy = Yx * Yx + Yy * Yy + Yz * Yz, zz = Zx * Zx + Zy * Zy + Zz * Zz, ss = Sx * Sx + Sy * Sy + Sz * Sz;
  const bool degenerate = yy < 1e-20 * zz * ss;
  const bool regular = anglesFromAxes<false>(Zx, Zy, Zz, Yx, Yy, Yz, tx - rx, ty - ry, tz - rz, off, az);
  return regular & !degenerate;
}

}  // namespace detail

//! Angle between the boresight direction and the direction to a target [rad].
inline double offBoresight(const Eigen::Vector3d& boresight, const Eigen::Vector3d& direction) {
  // atan2 of cross and dot: accurate near 0 and pi, unlike acos of the dot product.
  double c, d;
  detail::crossNormDot(boresight.x(), boresight.y(), boresight.z(), direction.x(), direction.y(), direction.z(), c, d);
  return fastAtan2(c, d);
}

//! Angles of the direction sat -> target in the yaw-steered frame of a satellite at `sat_m`
//! (Earth-centred), with the Sun at `sun_m` (Earth-centred, same axes).
inline BodyAngles gpsBodyAngles(const Eigen::Vector3d& sat_m, const Eigen::Vector3d& sun_m,
                                const Eigen::Vector3d& target_m) {
  BodyAngles a;
  if (detail::gpsBodyAnglesRegular(sat_m.x(), sat_m.y(), sat_m.z(), sun_m.x(), sun_m.y(), sun_m.z(), target_m.x(),
                                   target_m.y(), target_m.z(), a.off_boresight_rad, a.azimuth_rad))
    return a;
  // Sun on the boresight line (noon/midnight turn): any y normal to z will do; or a zero or
  // non-finite component pair (std::atan2's conventions).
  const Eigen::Vector3d Z = -sat_m, S = sun_m - sat_m, D = target_m - sat_m;
  Eigen::Vector3d Y = Z.cross(S);
  if (Y.squaredNorm() < 1e-20 * Z.squaredNorm() * S.squaredNorm()) Y = Z.unitOrthogonal();
  detail::anglesFromAxes<true>(Z.x(), Z.y(), Z.z(), Y.x(), Y.y(), Y.z(), D.x(), D.y(), D.z(), a.off_boresight_rad,
                               a.azimuth_rad);
  return a;
}

}  // namespace lnss::link
