#include "lnss/shapes/analytic_occluder.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lnss/core/error.hpp"

namespace lnss::shapes {

std::string_view toString(Blocker b) {
  switch (b) {
    case Blocker::None: return "none";
    case Blocker::Earth: return "Earth";
    case Blocker::Moon: return "Moon";
  }
  return "?";
}

double Ellipsoid::minSemiAxis_m() const { return std::min({a_m, b_m, c_m}); }

double minScaledRadius(const Eigen::Vector3d& from_B_m, const Eigen::Vector3d& to_B_m,
                       const Ellipsoid& e, double endpoint_margin_m) {
  const Eigen::Vector3d inv(1.0 / e.a_m, 1.0 / e.b_m, 1.0 / e.c_m);
  const Eigen::Vector3d o = from_B_m.cwiseProduct(inv);
  const Eigen::Vector3d d = (to_B_m - from_B_m).cwiseProduct(inv);
  const double len_m = (to_B_m - from_B_m).norm();
  // Parameter window [t_lo, t_hi] with the endpoint margins removed.
  double t_lo = 0.0, t_hi = 1.0;
  if (len_m > 2.0 * endpoint_margin_m) {
    t_lo = endpoint_margin_m / len_m;
    t_hi = 1.0 - t_lo;
  } else {
    t_lo = t_hi = 0.5;  // degenerate segment: test its midpoint only
  }
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? -o.dot(d) / dd : t_lo;
  t = std::clamp(t, t_lo, t_hi);
  return (o + t * d).norm();
}

bool segmentHitsEllipsoid(const Eigen::Vector3d& from_B_m, const Eigen::Vector3d& to_B_m,
                          const Ellipsoid& e, double endpoint_margin_m) {
  return minScaledRadius(from_B_m, to_B_m, e, endpoint_margin_m) < 1.0;
}

double grazingDistance_m(const Eigen::Vector3d& from_B_m, const Eigen::Vector3d& to_B_m,
                         const Ellipsoid& e, double endpoint_margin_m) {
  return e.minSemiAxis_m() * (minScaledRadius(from_B_m, to_B_m, e, endpoint_margin_m) - 1.0);
}

void AnalyticOccluderSettings::validate() const {
  std::vector<InputError> errs;
  auto need = [&](bool ok, const char* field, const char* expected) {
    if (!ok) errs.emplace_back("AnalyticOccluderSettings", 0, field, expected);
  };
  need(earth_equatorial_m > 0.0 && std::isfinite(earth_equatorial_m), "earth_equatorial_m", "> 0 [m]");
  need(earth_polar_m > 0.0 && std::isfinite(earth_polar_m), "earth_polar_m", "> 0 [m]");
  need(earth_inflation_m > -earth_polar_m && std::isfinite(earth_inflation_m), "earth_inflation_m",
       "> -earth_polar_m [m]");
  need(moon_radius_m > 0.0 && std::isfinite(moon_radius_m), "moon_radius_m", "> 0 [m]");
  need(endpoint_margin_m >= 0.0, "endpoint_margin_m", ">= 0 [m]");
  need(threads >= 0, "threads", ">= 0 (0 = all cores)");
  if (!errs.empty()) throw InputError::combine(errs);
}

struct AnalyticOccluder::Arena {
  tbb::task_arena arena;
  explicit Arena(int threads) : arena(threads > 0 ? threads : tbb::task_arena::automatic) {}
};

AnalyticOccluder::AnalyticOccluder(AnalyticOccluderSettings settings) : settings_(settings) {
  settings_.validate();
  const double h = settings_.earth_inflation_m;
  earth_ = Ellipsoid::spheroid(settings_.earth_equatorial_m + h, settings_.earth_polar_m + h);
  moon_ = Ellipsoid::sphere(settings_.moon_radius_m);
  earth_inv_ = {1.0 / earth_.a_m, 1.0 / earth_.b_m, 1.0 / earth_.c_m};
  moon_inv_ = Eigen::Vector3d::Constant(1.0 / moon_.a_m);
  arena_ = std::make_unique<Arena>(settings_.threads);
}

AnalyticOccluder::~AnalyticOccluder() = default;

void AnalyticOccluder::setPoses(const BodyPose& earth, const BodyPose& moon) {
  poses_ = {earth, moon};
}

namespace {
// Hot kernel: same result as segmentHitsEllipsoid, with precomputed inverse semi-axes, squared
// comparisons and the endpoint-margin square root taken only when the closest approach falls
// within the margin of an endpoint.
inline bool hitsFast(const Eigen::Vector3d& o_B, const Eigen::Vector3d& d_B,
                     const Eigen::Vector3d& inv, double margin_m) {
  const Eigen::Vector3d o = o_B.cwiseProduct(inv);
  const Eigen::Vector3d d = d_B.cwiseProduct(inv);
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? -o.dot(d) / dd : 0.5;
  const double len2 = d_B.squaredNorm();
  const double m2 = margin_m * margin_m;
  if (t < 0.5 ? (t <= 0.0 || t * t * len2 < m2) : (t >= 1.0 || (1.0 - t) * (1.0 - t) * len2 < m2)) {
    const double len = std::sqrt(len2);
    double t_lo = 0.5, t_hi = 0.5;
    if (len > 2.0 * margin_m) {
      t_lo = margin_m / len;
      t_hi = 1.0 - t_lo;
    }
    t = std::clamp(t, t_lo, t_hi);
  }
  return (o + t * d).squaredNorm() < 1.0;
}
}  // namespace

Blocker AnalyticOccluder::classify(const Segment& s, const EpochPoses& p) const {
  const double m = settings_.endpoint_margin_m;
  const Eigen::Vector3d d = s.to_m - s.from_m;
  {
    const Eigen::Matrix3d& R = p.earth.rotation;
    const Eigen::Vector3d a = R.transpose() * (s.from_m - p.earth.translation_m);
    const Eigen::Vector3d dB = R.transpose() * d;
    if (hitsFast(a, dB, earth_inv_, m)) return Blocker::Earth;
  }
  // The Moon is a sphere: its rotation does not matter.
  return hitsFast(s.from_m - p.moon.translation_m, d, moon_inv_, m) ? Blocker::Moon : Blocker::None;
}

void AnalyticOccluder::occluded(std::span<const Segment> segs, std::span<Blocker> out) const {
  if (out.size() != segs.size())
    throw InputError("AnalyticOccluder::occluded", 0, "out", "out.size() == segs.size()");
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segs.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i)
                          out[i] = classify(segs[i], poses_);
                      });
  });
}

void AnalyticOccluder::occludedPosed(std::span<const Segment> segs,
                                     std::span<const std::uint32_t> pose_index,
                                     std::span<const EpochPoses> poses,
                                     std::span<Blocker> out) const {
  if (out.size() != segs.size() || pose_index.size() != segs.size())
    throw InputError("AnalyticOccluder::occludedPosed", 0, "out, pose_index",
                     "the same size as segs");
  for (std::uint32_t k : pose_index)
    if (k >= poses.size())
      throw InputError("AnalyticOccluder::occludedPosed", 0, "pose_index", "< poses.size()");
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segs.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i)
                          out[i] = classify(segs[i], poses[pose_index[i]]);
                      });
  });
}

}  // namespace lnss::shapes
