#include "lnss/orbit/kepler.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"

namespace lnss::orbit {

using Eigen::Vector3d;

double eccentricAnomaly(double M, double e) {
  M = std::remainder(M, units::kTwoPi);
  double E = e < 0.8 ? M : (M >= 0 ? units::kPi : -units::kPi);  // Vallado alg. 2 start
  for (int it = 0; it < 50; ++it) {
    const double dE = (E - e * std::sin(E) - M) / (1.0 - e * std::cos(E));
    E -= dE;
    if (std::abs(dE) < 1e-15) break;
  }
  return E;
}

PosVel keplerToCartesian(const KeplerElements& k, double gm) {
  if (!(k.eccentricity >= 0.0 && k.eccentricity < 1.0)) {
    throw InputError("", 0, "eccentricity", "0 <= e < 1 (an ellipse)",
                     "got " + std::to_string(k.eccentricity));
  }
  if (!(k.semi_major_axis_m > 0.0)) {
    throw InputError("", 0, "semi_major_axis", "a > 0", "got " + std::to_string(k.semi_major_axis_m));
  }
  const double e = k.eccentricity, a = k.semi_major_axis_m;
  const double E = eccentricAnomaly(k.mean_anomaly_rad, e);
  const double cE = std::cos(E), sE = std::sin(E);
  const double sq = std::sqrt(1.0 - e * e);
  // Perifocal (PQW) position and velocity.
  const double r = a * (1.0 - e * cE);
  const Vector3d r_pqw(a * (cE - e), a * sq * sE, 0.0);
  const double n = std::sqrt(gm / (a * a * a));
  const Vector3d v_pqw(-a * n * sE * a / r, a * n * sq * cE * a / r, 0.0);
  // PQW -> reference frame: R3(-Ω) R1(-i) R3(-ω).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(k.raan_rad, Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(k.inclination_rad, Vector3d::UnitX()) *
                             Eigen::AngleAxisd(k.arg_periapsis_rad, Vector3d::UnitZ()))
                                .toRotationMatrix();
  return {R * r_pqw, R * v_pqw};
}

Vector3d eccentricityVector(const PosVel& pv, double gm) {
  const Vector3d& r = pv.position_m;
  const Vector3d& v = pv.velocity_mps;
  return v.cross(r.cross(v)) / gm - r / r.norm();
}

KeplerElements cartesianToKepler(const PosVel& pv, double gm) {
  const Vector3d& r = pv.position_m;
  const Vector3d& v = pv.velocity_mps;
  const double rn = r.norm();
  const Vector3d h = r.cross(v);
  const Vector3d evec = eccentricityVector(pv, gm);
  const double energy = v.squaredNorm() / 2.0 - gm / rn;
  if (!(energy < 0.0)) {
    throw InputError("", 0, "state", "a bound (elliptic) orbit", "the specific energy is >= 0");
  }
  KeplerElements k{};
  k.semi_major_axis_m = -gm / (2.0 * energy);
  k.eccentricity = evec.norm();
  k.inclination_rad = std::acos(std::clamp(h.z() / h.norm(), -1.0, 1.0));
  const Vector3d node = Vector3d::UnitZ().cross(h);
  const double nn = node.norm();
  constexpr double kSmall = 1e-11;
  const bool equatorial = nn < kSmall * h.norm();
  const bool circular = k.eccentricity < kSmall;
  // Ω: angle of the ascending node; ω: periapsis from the node; ν from periapsis. Special
  // cases (Vallado alg. 9): equatorial -> Ω = 0 and ω measured from x; circular -> ω = 0
  // and the anomaly measured from the node (argument of latitude).
  k.raan_rad = equatorial ? 0.0 : std::atan2(node.y(), node.x());
  const Vector3d n_hat = equatorial ? Vector3d::UnitX() : Vector3d(node / nn);
  const Vector3d w_hat = h.normalized().cross(n_hat);  // 90° ahead of the node in the plane
  double nu = 0.0;
  if (circular) {
    k.arg_periapsis_rad = 0.0;
    nu = std::atan2(r.dot(w_hat), r.dot(n_hat));
  } else {
    k.arg_periapsis_rad = std::atan2(evec.dot(w_hat), evec.dot(n_hat));
    const Vector3d p_hat = evec / k.eccentricity;
    const Vector3d q_hat = h.normalized().cross(p_hat);
    nu = std::atan2(r.dot(q_hat), r.dot(p_hat));
  }
  const double e = k.eccentricity;
  const double E = 2.0 * std::atan(std::sqrt((1.0 - e) / (1.0 + e)) * std::tan(nu / 2.0));
  k.mean_anomaly_rad = E - e * std::sin(E);
  return k;
}

PosVel propagateTwoBody(const PosVel& pv, double gm, double dt_s) {
  KeplerElements k = cartesianToKepler(pv, gm);
  const double n = std::sqrt(gm / std::pow(k.semi_major_axis_m, 3));
  k.mean_anomaly_rad = std::remainder(k.mean_anomaly_rad + n * dt_s, units::kTwoPi);
  return keplerToCartesian(k, gm);
}

}  // namespace lnss::orbit
