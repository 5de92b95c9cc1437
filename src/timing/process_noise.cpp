#include "lnss/timing/process_noise.hpp"

#include <numbers>

#include "lnss/core/units.hpp"

namespace lnss::timing {

Eigen::Matrix2d transition(double dt_s) {
  Eigen::Matrix2d F;
  F << 1.0, dt_s, 0.0, 1.0;
  return F;
}

Eigen::Matrix2d processNoiseExact_s(double h0, double h_m2, double dt_s) {
  const double s_f = h0 / 2.0;                                     // [s]   white FM
  const double s_g = 2.0 * std::numbers::pi * std::numbers::pi * h_m2;  // [1/s] random-walk FM
  Eigen::Matrix2d Q;
  Q(0, 0) = s_f * dt_s + s_g * dt_s * dt_s * dt_s / 3.0;
  Q(0, 1) = Q(1, 0) = s_g * dt_s * dt_s / 2.0;
  Q(1, 1) = s_g * dt_s;
  return Q;
}

Eigen::Matrix2d processNoise(const ClockModel& clock, double dt_s) {
  Eigen::Matrix2d Q = processNoiseExact_s(clock.h0, clock.h_m2, dt_s);
  Q(0, 0) += 2.0 * clock.h_m1 * dt_s * dt_s;  // flicker FM, van Dierendonck et al. 1984
  constexpr double c2 = units::kSpeedOfLight_mps * units::kSpeedOfLight_mps;
  return Q * c2;
}

}  // namespace lnss::timing
