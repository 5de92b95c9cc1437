#include "lnss/timing/filter.hpp"

#include <cmath>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/timing/process_noise.hpp"

namespace lnss::timing {
namespace {

// One scalar measurement z of state component i with variance r, Joseph form.
void scalarUpdate(Eigen::Vector2d& x, Eigen::Matrix2d& P, int i, double z, double r) {
  const double S = P(i, i) + r;
  const Eigen::Vector2d K = P.col(i) / S;
  x += K * (z - x(i));
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  A.col(i) -= K;  // I - K H with H = e_i^T
  P = A * P * A.transpose() + (r * K) * K.transpose();
}

}  // namespace

void checkCovariance(const Eigen::Matrix2d& P, const char* where) {
  // Called after every time and measurement update: |P01 - P10| <= 1e-9 sqrt|P00 P11| compared
  // squared, without the square root's latency (the same test for finite P).
  const bool finite = P.allFinite();
  const double asym = P(0, 1) - P(1, 0);
  const bool symmetric = asym * asym <= 1e-18 * std::abs(P(0, 0) * P(1, 1));
  const double det = P(0, 0) * P(1, 1) - P(0, 1) * P(1, 0);
  if (!finite || !symmetric || !(P(0, 0) > 0.0) || !(P(1, 1) > 0.0) || !(det > 0.0)) {
    throw NumericalError(std::string("clock covariance not symmetric positive definite after ") + where +
                         ": P = [" + std::to_string(P(0, 0)) + ", " + std::to_string(P(0, 1)) + "; " +
                         std::to_string(P(1, 0)) + ", " + std::to_string(P(1, 1)) + "]");
  }
}

ClockState predict(const ClockState& s, const ClockModel& clock, Duration dt) {
  const double dt_s = dt.toSeconds();
  const Eigen::Matrix2d F = transition(dt_s);
  ClockState out;
  out.epoch = s.epoch + dt;
  out.x = F * s.x;
  out.P = F * s.P * F.transpose() + processNoise(clock, dt_s);
  return out;
}

ClockState update(const ClockState& s, std::span<const ClockMeasurement> z) {
  // Every pseudorange residual observes the bias alone (H = [1 0]) with independent noise, so
  // together they are exactly one measurement: the information-weighted mean
  // z = sum(z_i / r_i) / sum(1 / r_i) with variance r = 1 / sum(1 / r_i) (the sufficient
  // statistic; the batch Kalman update with the stacked H gives the same P+ and x+). Likewise
  // the rates for the drift. Two scalar Joseph updates then replace 2n.
  double w_pr = 0.0, wz_pr = 0.0, w_rate = 0.0, wz_rate = 0.0;
  for (const ClockMeasurement& m : z) {
    if (!(m.pr_variance_m2 > 0.0) || (m.has_rate && !(m.rate_variance_m2ps2 > 0.0)))
      throw NumericalError("clock measurement with a variance that is not > 0");
    w_pr += 1.0 / m.pr_variance_m2;
    wz_pr += m.pr_residual_m / m.pr_variance_m2;
    if (m.has_rate) {
      w_rate += 1.0 / m.rate_variance_m2ps2;
      wz_rate += m.rate_residual_mps / m.rate_variance_m2ps2;
    }
  }
  ClockState out = s;
  if (w_pr > 0.0) scalarUpdate(out.x, out.P, kBias, wz_pr / w_pr, 1.0 / w_pr);
  if (w_rate > 0.0) scalarUpdate(out.x, out.P, kDrift, wz_rate / w_rate, 1.0 / w_rate);
  return out;
}

}  // namespace lnss::timing
