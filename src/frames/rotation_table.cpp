#include "lnss/frames/rotation_table.hpp"

#include <algorithm>
#include <cmath>

#include "lnss/core/error.hpp"

namespace lnss {

RotationTable::RotationTable(const FrameService& frames, FrameId from, FrameId to, const Epoch& start,
                             const Epoch& stop, const Duration& step)
    : origin_(start), step_s_(step.toSeconds()) {
  if (!(step_s_ > 0)) throw UsageError("RotationTable: the node step must be positive");
  const double span_s = (stop - start).toSeconds();
  const int n = static_cast<int>(std::ceil(std::max(span_s, 0.0) / step_s_)) + 2;
  q_.reserve(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Quaterniond q(frames.rotation(from, to, start + Duration::seconds(step_s_ * i)));
    q.normalize();
    // Keep neighbouring quaternions in the same hemisphere so slerp takes the short way.
    if (!q_.empty() && q_.back().dot(q) < 0) q.coeffs() = -q.coeffs();
    q_.push_back(q);
  }
}

Eigen::Matrix3d RotationTable::rotation(double t_s) const {
  const double x = std::clamp(t_s / step_s_, 0.0, static_cast<double>(q_.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), q_.size() - 2);
  return q_[i].slerp(x - static_cast<double>(i), q_[i + 1]).toRotationMatrix();
}

}  // namespace lnss
