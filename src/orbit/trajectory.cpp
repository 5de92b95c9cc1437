// Sampled trajectories: node table, Hermite and Lagrange interpolation (see trajectory.hpp).
#include "lnss/orbit/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/core/interpolation.hpp"

namespace lnss::orbit {

namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string spanText(const Epoch& a, const Epoch& b) {
  return a.toIso8601(TimeScale::TAI, 6) + " TAI .. " + b.toIso8601(TimeScale::TAI, 6) + " TAI";
}

}  // namespace

void InterpolationSettings::validate() const {
  if (lagrange_degree < 1 || lagrange_degree > 32) {
    throw InputError("interpolation settings", 0, "lagrange_degree", "an integer in 1..32",
                     "got " + std::to_string(lagrange_degree));
  }
}

Trajectory::Trajectory(FrameId frame, std::vector<Node> nodes, InterpolationSettings settings,
                       std::string dataset)
    : frame_(frame), nodes_(std::move(nodes)), settings_(settings), dataset_(std::move(dataset)) {
  settings_.validate();
  if (nodes_.size() < 2) {
    throw InputError(dataset_, 0, "nodes", "at least 2 states to interpolate between",
                     "got " + std::to_string(nodes_.size()));
  }
  if (settings_.method == InterpolationMethod::Lagrange &&
      nodes_.size() < static_cast<std::size_t>(settings_.lagrange_degree) + 1) {
    throw InputError(dataset_, 0, "nodes",
                     "at least degree+1 = " + std::to_string(settings_.lagrange_degree + 1) +
                         " states for Lagrange interpolation",
                     "got " + std::to_string(nodes_.size()));
  }
  const bool with_acc = nodes_.front().acceleration_mps2.has_value();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    if (!finite(n.pv.position_m) || !finite(n.pv.velocity_mps)) {
      throw InputError(dataset_, i + 1, "state", "finite position and velocity");
    }
    if (n.acceleration_mps2.has_value() != with_acc) {
      throw InputError(dataset_, i + 1, "acceleration", "accelerations on every node or on none");
    }
    if (with_acc && !finite(*n.acceleration_mps2)) {
      throw InputError(dataset_, i + 1, "acceleration", "a finite acceleration");
    }
    if (i > 0 && !(nodes_[i - 1].epoch < n.epoch)) {
      throw InputError(dataset_, i + 1, "epoch", "epochs strictly increasing",
                       n.epoch.toIso8601(TimeScale::TAI, 9) + " TAI does not follow " +
                           nodes_[i - 1].epoch.toIso8601(TimeScale::TAI, 9) + " TAI");
    }
  }
  // A uniform grid (the propagator's and the resampler's output) is indexed directly.
  const Duration h = nodes_[1].epoch - nodes_[0].epoch;
  bool uniform = true;
  for (std::size_t i = 2; i < nodes_.size() && uniform; ++i) uniform = nodes_[i].epoch - nodes_[i - 1].epoch == h;
  if (uniform) uniform_step_s_ = h.toSeconds();
}

void Trajectory::checkCoverage(const Epoch& t) const {
  if (t < nodes_.front().epoch || t > nodes_.back().epoch) {
    throw CoverageError(dataset_, t.toIso8601(TimeScale::TAI, 6) + " TAI",
                        spanText(nodes_.front().epoch, nodes_.back().epoch));
  }
}

std::size_t Trajectory::intervalIndex(const Epoch& t) const {
  if (uniform_step_s_ > 0.0) {
    // The estimate from the step, then settled by exact epoch comparisons, so the interval is
    // the one the search below returns (a node belongs to the interval it starts).
    const double x = std::floor((t - nodes_.front().epoch).toSeconds() / uniform_step_s_);
    std::size_t i = static_cast<std::size_t>(std::clamp(x, 0.0, static_cast<double>(nodes_.size() - 2)));
    while (i + 2 < nodes_.size() && !(t < nodes_[i + 1].epoch)) ++i;
    while (i > 0 && t < nodes_[i].epoch) --i;
    return i;
  }
  // First node strictly after t; the interval starts one before it (the last interval for t at
  // the final node).
  const auto it = std::upper_bound(nodes_.begin(), nodes_.end(), t,
                                   [](const Epoch& e, const Node& n) { return e < n.epoch; });
  const std::size_t after = static_cast<std::size_t>(it - nodes_.begin());
  return std::min(after, nodes_.size() - 1) - 1;
}

PosVel Trajectory::state(const Epoch& t) const {
  checkCoverage(t);
  const std::size_t i = intervalIndex(t);
  if (settings_.method == InterpolationMethod::Lagrange) return lagrange(i, t);
  return hermite(i, t, nullptr);
}

std::optional<Eigen::Vector3d> Trajectory::acceleration(const Epoch& t) const {
  checkCoverage(t);
  if (!hasAccelerations()) return std::nullopt;
  Eigen::Vector3d a_mps2;
  (void)hermite(intervalIndex(t), t, &a_mps2);
  return a_mps2;
}

PosVel Trajectory::hermite(std::size_t i, const Epoch& t, Eigen::Vector3d* acc_mps2) const {
  const Node& n0 = nodes_[i];
  const Node& n1 = nodes_[i + 1];
  const double h_s = (n1.epoch - n0.epoch).toSeconds();
  const double s = (t - n0.epoch).toSeconds() / h_s;  // in [0, 1]
  const Eigen::Vector3d& p0 = n0.pv.position_m;
  const Eigen::Vector3d& p1 = n1.pv.position_m;
  const Eigen::Vector3d& v0 = n0.pv.velocity_mps;
  const Eigen::Vector3d& v1 = n1.pv.velocity_mps;
  // The kernels reproduce the nodes bit for bit (interpolation.hpp).
  if (n0.acceleration_mps2 && n1.acceleration_mps2) {
    // Quintic Hermite: matches p, p', p'' at both ends.
    const Eigen::Vector3d& a0 = *n0.acceleration_mps2;
    const Eigen::Vector3d& a1 = *n1.acceleration_mps2;
    const interp::QuinticHermite w = interp::quinticHermite(s, h_s);
    if (acc_mps2 != nullptr) *acc_mps2 = interp::apply(w.second, p0, v0, a0, p1, v1, a1);
    return {interp::apply(w.value, p0, v0, a0, p1, v1, a1), interp::apply(w.derivative, p0, v0, a0, p1, v1, a1)};
  }
  // Cubic Hermite: matches p and p' at both ends.
  const interp::CubicHermite w = interp::cubicHermite(s, h_s);
  return {interp::apply(w.value, p0, v0, p1, v1), interp::apply(w.derivative, p0, v0, p1, v1)};
}

PosVel Trajectory::lagrange(std::size_t i, const Epoch& t) const {
  const std::size_t npts = static_cast<std::size_t>(settings_.lagrange_degree) + 1;
  // Window centred on the interval [i, i+1], moved inwards at the ends of the table.
  const std::ptrdiff_t centred = static_cast<std::ptrdiff_t>(i + 1) -
                                 static_cast<std::ptrdiff_t>(npts / 2);
  const std::ptrdiff_t last_start = static_cast<std::ptrdiff_t>(nodes_.size() - npts);
  const std::size_t start = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(centred, 0, last_start));
  const Epoch& ref = nodes_[i].epoch;  // local time origin, keeps offsets small
  std::array<double, interp::kMaxLagrangePoints> x, l;  // lagrange_degree <= 32
  for (std::size_t j = 0; j < npts; ++j) x[j] = (nodes_[start + j].epoch - ref).toSeconds();
  interp::lagrangeBasis(std::span<const double>(x.data(), npts), (t - ref).toSeconds(), l);
  PosVel out;
  for (std::size_t j = 0; j < npts; ++j) {
    out.position_m += l[j] * nodes_[start + j].pv.position_m;
    out.velocity_mps += l[j] * nodes_[start + j].pv.velocity_mps;
  }
  return out;
}

Trajectory Trajectory::resampled(const Duration& step) const {
  if (step <= Duration()) {
    throw InputError(dataset_, 0, "step", "a positive resampling step");
  }
  const Epoch first = nodes_.front().epoch, last = nodes_.back().epoch;
  std::vector<Node> out;
  auto add = [&](const Epoch& t) {
    Node n{t, state(t), std::nullopt};
    if (hasAccelerations()) n.acceleration_mps2 = acceleration(t);
    out.push_back(std::move(n));
  };
  for (std::int64_t k = 0;; ++k) {
    const Epoch t = first + step * k;
    if (!(t < last)) break;
    add(t);
  }
  add(last);
  InterpolationSettings s = settings_;
  if (s.method == InterpolationMethod::Lagrange) {
    s.lagrange_degree = std::min<int>(s.lagrange_degree, static_cast<int>(out.size()) - 1);
  }
  return Trajectory(frame_, std::move(out), s, dataset_);
}

Trajectory Trajectory::withInterpolation(const InterpolationSettings& settings) const {
  return Trajectory(frame_, nodes_, settings, dataset_);
}

}  // namespace lnss::orbit
