#include "lnss/coverage/coverage.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/core/statistics.hpp"

namespace lnss::coverage {
Site makeSite(std::string name, double lat_deg, double lon_deg, double height_m, double mask_deg, const std::string& where) {
  std::vector<InputError> p;
  if (!(lat_deg >= -90.0 && lat_deg <= 90.0)) p.emplace_back(where, 0, "lat_deg", "a latitude in [-90, 90] deg", "got " + std::to_string(lat_deg));
  if (!std::isfinite(lon_deg)) p.emplace_back(where, 0, "lon_deg", "a finite longitude [deg]", "got " + std::to_string(lon_deg));
  if (!(mask_deg >= 0.0 && mask_deg < 90.0))
    p.emplace_back(where, 0, "elevation_mask_deg", "a mask in [0, 90) deg", "got " + std::to_string(mask_deg));
  if (!(height_m >= -10e3 && height_m <= 1e6)) p.emplace_back(where, 0, "height_m", "a height in [-10 km, 1000 km]", "got " + std::to_string(height_m));
  if (!p.empty()) throw InputError::combine(p);
  Site s;
  s.name = std::move(name);
  s.named = !s.name.empty();
  s.lat_rad = lat_deg * units::kDegree;
  s.lon_rad = lon_deg * units::kDegree;
  s.height_m = height_m;
  s.mask_rad = mask_deg * units::kDegree;
  const double cl = std::cos(s.lat_rad), sl = std::sin(s.lat_rad), co = std::cos(s.lon_rad), so = std::sin(s.lon_rad);
  const Eigen::Vector3d up(cl * co, cl * so, sl), east(-so, co, 0.0), north(-sl * co, -sl * so, cl);
  s.position_me_m = (kMoonRadius_m + height_m) * up;
  s.enu_me.col(0) = east;
  s.enu_me.col(1) = north;
  s.enu_me.col(2) = up;
  return s;
}

std::vector<Site> gridSites(double lat_min_deg, double lat_max_deg, double lon_min_deg, double lon_max_deg, double spacing_km,
                            double height_m, double mask_deg, const std::string& where) {
  std::vector<InputError> p;
  if (!(lat_min_deg >= -90.0 && lat_max_deg <= 90.0 && lat_min_deg <= lat_max_deg))
    p.emplace_back(where, 0, "lat_min_deg", "-90 <= lat_min_deg <= lat_max_deg <= 90");
  if (!(lon_max_deg > lon_min_deg && lon_max_deg - lon_min_deg <= 360.0))
    p.emplace_back(where, 0, "lon_max_deg", "lon_min_deg < lon_max_deg <= lon_min_deg + 360");
  if (!(spacing_km >= 0.1 && spacing_km <= 5000.0)) p.emplace_back(where, 0, "spacing_km", "a spacing in [0.1, 5000] km");
  if (!p.empty()) throw InputError::combine(p);
  const double step_deg = spacing_km * 1e3 / kMoonRadius_m / units::kDegree;
  const int rings = std::max(1, static_cast<int>(std::round((lat_max_deg - lat_min_deg) / step_deg)) + 1);
  std::vector<Site> out;
  for (int i = 0; i < rings; ++i) {
    const double lat = rings == 1 ? lat_min_deg : lat_min_deg + (lat_max_deg - lat_min_deg) * i / (rings - 1);
    const double circ_km = 2.0 * std::numbers::pi * kMoonRadius_m * 1e-3 * std::cos(lat * units::kDegree) * (lon_max_deg - lon_min_deg) / 360.0;
    const int n = std::abs(lat) > 90.0 - 1e-9 ? 1 : std::max(1, static_cast<int>(std::round(circ_km / spacing_km)));
    for (int j = 0; j < n; ++j)
      out.push_back(makeSite("", lat, lon_min_deg + (lon_max_deg - lon_min_deg) * (j + 0.5) / n, height_m, mask_deg, where));
  }
  return out;
}

double Site::horizonAt(double az_rad) const {
  if (horizon_rad.empty()) return -std::numbers::pi / 2;
  const double step = 2.0 * std::numbers::pi / static_cast<double>(horizon_rad.size());
  double a = std::fmod(az_rad, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  const double f = a / step;
  const std::size_t i = static_cast<std::size_t>(f) % horizon_rad.size(), j = (i + 1) % horizon_rad.size();
  const double w = f - std::floor(f);
  return (1.0 - w) * horizon_rad[i] + w * horizon_rad[j];
}

void Site::standOn(double r) {
  surface_radius_m = r;
  position_me_m = (r + height_m) * enu_me.col(2);
}

EpochGeometry siteGeometry(const Eigen::Vector3d& site, const Eigen::Matrix3d& enu, double mask_rad,
                           std::span<const Eigen::Vector3d> sats, std::span<const double> uere_m, const Site* horizon) {
  EpochGeometry g;
  const double sin_mask = std::sin(mask_rad);
  const bool terrain = horizon && !horizon->horizon_rad.empty();
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero(), Aw = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < sats.size(); ++i) {
    const Eigen::Vector3d e = enu.transpose() * (sats[i] - site).normalized();  // ENU line of sight
    if (e(2) < sin_mask) continue;
    if (terrain && std::asin(std::clamp(e(2), -1.0, 1.0)) < horizon->horizonAt(std::atan2(e(0), e(1)))) continue;
    ++g.visible;
    const Eigen::Vector4d h(-e(0), -e(1), -e(2), 1.0);
    A.noalias() += h * h.transpose();
    Aw.noalias() += h * h.transpose() / (uere_m[i] * uere_m[i]);
  }
  if (g.visible < 4) return g;
  const Eigen::LDLT<Eigen::Matrix4d> l(A), lw(Aw);
  if (l.info() != Eigen::Success || lw.info() != Eigen::Success || !(l.rcond() > 1e-12)) return g;
  const Eigen::Matrix4d G = l.solve(Eigen::Matrix4d::Identity()), C = lw.solve(Eigen::Matrix4d::Identity());
  if (!(G.diagonal().array() > 0.0).all()) return g;
  g.fix = true;
  g.gdop = std::sqrt(G.trace());
  g.pdop = std::sqrt(G(0, 0) + G(1, 1) + G(2, 2));
  g.hdop = std::sqrt(G(0, 0) + G(1, 1));
  g.vdop = std::sqrt(G(2, 2));
  g.tdop = std::sqrt(G(3, 3));
  g.position_sigma_m = std::sqrt(C(0, 0) + C(1, 1) + C(2, 2));
  g.time_sigma_m = std::sqrt(C(3, 3));
  return g;
}

SiteMetrics siteMetrics(std::span<const EpochGeometry> series, double step_s) {
  SiteMetrics m;
  if (series.empty()) return m;
  std::vector<double> pdop, perr;
  int ge1 = 0, run = 0, max_run = 0;
  double sg = 0, sp = 0, sh = 0, sv = 0, st = 0;
  for (const EpochGeometry& g : series) {
    ge1 += g.visible >= 1;
    if (g.fix) {
      pdop.push_back(g.pdop);
      perr.push_back(g.position_sigma_m);
      sg += g.gdop, sp += g.pdop, sh += g.hdop, sv += g.vdop, st += g.tdop;
      run = 0;
    } else {
      max_run = std::max(max_run, ++run);
    }
  }
  const double n = static_cast<double>(series.size()), nf = static_cast<double>(std::max<std::size_t>(pdop.size(), 1));
  m.availability_ge1_percent = 100.0 * ge1 / n;
  m.availability_ge4_percent = 100.0 * static_cast<double>(pdop.size()) / n;
  m.gdop_mean = sg / nf;
  m.pdop_mean = sp / nf;
  m.hdop_mean = sh / nf;
  m.vdop_mean = sv / nf;
  m.tdop_mean = st / nf;
  m.pdop_median = percentile(pdop, 0.5);
  m.pdop_p95 = percentile(pdop, 0.95);
  m.position_error_p95_m = percentile(perr, 0.95);
  m.max_outage_s = max_run * step_s;
  return m;
}

bool siteMetric(const SiteMetrics& m, std::string_view name, double& value) {
  const double fields[] = {m.availability_ge1_percent, m.availability_ge4_percent, m.gdop_mean, m.pdop_mean, m.pdop_median, m.pdop_p95,
                           m.hdop_mean, m.vdop_mean, m.tdop_mean, m.max_outage_s, m.position_error_p95_m};
  static_assert(std::size(fields) == std::size(kSiteMetricNames));
  for (std::size_t i = 0; i < std::size(fields); ++i) {
    if (name == kSiteMetricNames[i]) {
      value = fields[i];
      return true;
    }
  }
  return false;
}

}  // namespace lnss::coverage
