// BodyStateTable: the nodes and their differenced velocities (see body_state_table.hpp).
#include "lnss/ephem/body_state_table.hpp"

#include <cmath>

#include "lnss/core/error.hpp"

namespace lnss {

BodyStateTable::BodyStateTable(const Ephemeris& eph, Body target, Body center, const Epoch& reference,
                               double first_s, double last_s, double margin_s, double step_s)
    : name_(std::string(toString(target)) + " relative to " + std::string(toString(center)) + " (" +
            std::string(eph.name()) + ", table)"),
      reference_(reference) {
  if (!std::isfinite(first_s) || !std::isfinite(last_s) || !(margin_s >= 0.0) || !(step_s > 0.0) ||
      !std::isfinite(margin_s) || !std::isfinite(step_s))
    throw UsageError("BodyStateTable: a finite span, a margin >= 0 and a step > 0");
  double lo = std::min(first_s, last_s) - margin_s, hi = std::max(first_s, last_s) + margin_s;
  std::size_t n = static_cast<std::size_t>(std::ceil((hi - lo) / step_s)) + 1;
  if (n < 5) {  // widened symmetrically to the differencing stencil's 5 nodes (a span under an hour)
    const double widen_s = 0.5 * (4.0 * step_s - (hi - lo));
    lo -= widen_s;
    hi += widen_s;
    n = 5;
  }
  grid_ = {lo, step_s, n};
  r_m_.resize(n);
  v_mps_.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    r_m_[k] = eph.state(target, center, reference + Duration::seconds(lo + static_cast<double>(k) * step_s)).position_m;
  // 5-point differences of the positions (the derivative rule, see the header): central inside,
  // one-sided 5-point formulas at the two first and the two last nodes.
  const double h = step_s;
  const auto& y = r_m_;
  for (std::size_t k = 0; k < n; ++k) {
    if (k >= 2 && k + 2 < n) {
      v_mps_[k] = (y[k - 2] - 8.0 * y[k - 1] + 8.0 * y[k + 1] - y[k + 2]) / (12 * h);
    } else if (k < 2) {
      v_mps_[k] = k == 0 ? Eigen::Vector3d((-25.0 * y[0] + 48.0 * y[1] - 36.0 * y[2] + 16.0 * y[3] - 3.0 * y[4]) / (12 * h))
                         : Eigen::Vector3d((-3.0 * y[0] - 10.0 * y[1] + 18.0 * y[2] - 6.0 * y[3] + y[4]) / (12 * h));
    } else {
      const std::size_t e = n - 1;
      v_mps_[k] = k == e ? Eigen::Vector3d((25.0 * y[e] - 48.0 * y[e - 1] + 36.0 * y[e - 2] - 16.0 * y[e - 3] + 3.0 * y[e - 4]) / (12 * h))
                         : Eigen::Vector3d((3.0 * y[e] + 10.0 * y[e - 1] - 18.0 * y[e - 2] + 6.0 * y[e - 3] - y[e - 4]) / (12 * h));
    }
  }
}

void BodyStateTable::throwCoverage(double t_s) const {
  const auto at = [&](double s) { return (reference_ + Duration::seconds(s)).toIso8601(TimeScale::TDB, 3) + " TDB"; };
  if (grid_.nodes < 2) throw CoverageError("an empty body-state table", at(t_s), "nothing");
  throw CoverageError(name_, std::isfinite(t_s) ? at(t_s) : "t = " + std::to_string(t_s) + " s",
                      at(grid_.first) + " .. " + at(grid_.last()));
}

}  // namespace lnss
