#include "lnss/pipeline/coverage.hpp"

#include <chrono>
#include <cstdio>
#include <string>

#include <tbb/parallel_for.h>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "wall_time.hpp"
#include "lnss/core/units.hpp"
#include "lnss/pipeline/estimate.hpp"
#include "lnss/timing/clock.hpp"

namespace lnss::pipeline {
namespace {
using nlohmann::json;
}  // namespace

std::vector<coverage::Site> sceneSites(const scene::SceneSettings& scene) {
  const std::string f = scene.file.string();
  std::vector<coverage::Site> out;
  for (std::size_t i = 0; i < scene.users.size(); ++i) {
    const scene::UserSite& u = scene.users[i];
    out.push_back(coverage::makeSite(u.name, u.lat_deg, u.lon_deg, u.height_m, u.elevation_mask_deg,
                                     f + " [[users]] " + std::to_string(i)));
  }
  if (scene.user_grid.enabled) {
    const scene::UserGrid& g = scene.user_grid;
    const std::vector<coverage::Site> grid = coverage::gridSites(g.lat_min_deg, g.lat_max_deg, g.lon_min_deg, g.lon_max_deg,
                                                                 g.spacing_km, g.height_m, g.elevation_mask_deg, f + " [user_grid]");
    out.insert(out.end(), grid.begin(), grid.end());
  }
  if (out.empty()) throw InputError(f, 0, "users", "[[users]] sites or a [user_grid]", "the scene has no users");
  return out;
}

void applyTerrain(std::vector<coverage::Site>& sites, const shapes::Occluder& occ, FrameId moon_frame, const std::string& where,
                  double range_m) {
  if (moon_frame != FrameId::MoonME)
    throw InputError(where, 0, "shapes.moon", "a Moon mesh in the mean-Earth frame (MoonME) for site terrain", "it is in another frame");
  // The Moon at the origin of its own frame, the Earth far away (it blocks nothing here).
  std::vector<shapes::EpochPoses> poses(1);
  poses[0].moon = shapes::BodyPose{};
  poses[0].earth.translation_m = Eigen::Vector3d(1e13, 0.0, 0.0);
  const std::size_t n = sites.size();
  std::vector<shapes::Segment> segs;
  std::vector<std::uint32_t> pose_index;
  std::vector<shapes::Blocker> out;
  auto cast = [&]() {
    pose_index.assign(segs.size(), 0u);
    out.assign(segs.size(), shapes::Blocker::None);
    occ.occludedPosed(segs, pose_index, poses, out);
  };
  // 1. The surface under each site.
  std::vector<double> lo(n, coverage::kMoonRadius_m - 12e3), hi(n, coverage::kMoonRadius_m + 12e3);
  for (int it = 0; it < 20; ++it) {
    segs.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d up = sites[i].enu_me.col(2);
      segs[i] = {0.5 * (lo[i] + hi[i]) * up, (coverage::kMoonRadius_m + 30e3) * up};
    }
    cast();
    for (std::size_t i = 0; i < n; ++i) (out[i] != shapes::Blocker::None ? lo[i] : hi[i]) = 0.5 * (lo[i] + hi[i]);
  }
  for (std::size_t i = 0; i < n; ++i) sites[i].standOn(hi[i]);
  // 2. The horizon: per site and azimuth, the lowest clear elevation.
  constexpr int A = coverage::kHorizonAzimuths;
  std::vector<double> el_lo(n * A, -30.0 * units::kDegree), el_hi(n * A, 60.0 * units::kDegree);
  auto dir = [&](std::size_t i, int a, double el) {
    const double az = 2.0 * units::kPi * a / A;
    const Eigen::Matrix3d& e = sites[i].enu_me;
    return (std::cos(el) * (std::sin(az) * e.col(0) + std::cos(az) * e.col(1)) + std::sin(el) * e.col(2)).eval();
  };
  for (int it = 0; it < 14; ++it) {
    segs.resize(n * A);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < A; ++a) {
        const std::size_t q = i * A + static_cast<std::size_t>(a);
        const Eigen::Vector3d& p = sites[i].position_me_m;
        segs[q] = {p, p + range_m * dir(i, a, 0.5 * (el_lo[q] + el_hi[q]))};
      }
    cast();
    for (std::size_t q = 0; q < n * A; ++q) (out[q] != shapes::Blocker::None ? el_lo[q] : el_hi[q]) = 0.5 * (el_lo[q] + el_hi[q]);
  }
  for (std::size_t i = 0; i < n; ++i) sites[i].horizon_rad.assign(el_hi.begin() + static_cast<std::ptrdiff_t>(i * A),
                                                                  el_hi.begin() + static_cast<std::ptrdiff_t>((i + 1) * A));
}

std::vector<double> lnssUere(const Environment& env, const SharedGeometry& g, const RunSpan& span,
                             const std::vector<std::pair<std::string, orbit::Trajectory>>& trajectories, double* runs_s) {
  const scene::CoverageChoice& cc = env.scene().coverage;
  std::vector<double> out;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [name, traj] : trajectories) {
    if (cc.uere_m) {
      out.push_back(*cc.uere_m);
      continue;
    }
    ObserveSettings os;
    os.rows = visibility::TimelineRows::Trackable;
    const Observation obs = observe(env, g, name, traj, span, os);
    EstimateSettings es;
    es.filter.m = cc.m;
    es.filter.record_timeseries = false;
    es.filter.clock_states = env.scene().clock_states;
    es.measurement.errors = env.scene().error_model;
    es.t_pred_s = span.step.toSeconds();
    const Estimate e = estimate(trackingPlanOf(obs.timeline), timing::builtinClock(cc.clock), es);
    out.push_back(e.result.lunar_uere_m.mean);
  }
  if (runs_s) *runs_s = secondsSince(t0);
  return out;
}

void requireSitesOnTerrain(const std::vector<coverage::Site>& sites, const BodyShapes& bodies, const std::string& where) {
  if (!bodies.moon_dem_coverage) return;
  const shapes::DemCoverage& cov = *bodies.moon_dem_coverage;
  for (const coverage::Site& site : sites) {
    if (cov.covers(site.lat_rad)) continue;
    char at[160];
    std::snprintf(at, sizeof at, "%s at latitude %.4f°", site.name.empty() ? "a [user_grid] site" : ("site '" + site.name + "'").c_str(),
                  site.lat_rad / units::kDegree);
    throw InputError(where, 0, site.name.empty() ? (site.lat_rad < 0.0 ? "user_grid.lat_max_deg" : "user_grid.lat_min_deg") : "users.lat_deg",
                     "every site inside the DEM terrain's coverage: " + cov.describe(), std::string(at) + " lies outside it");
  }
}

CoverageResult computeCoverage(const Environment& env, const SharedGeometry& g, const RunSpan& span,
                               const std::vector<std::pair<std::string, orbit::Trajectory>>& trajectories,
                               const std::vector<double>& uere_m, const BodyShapes* terrain, int part, int parts) {
  if (trajectories.empty())
    throw InputError(env.scene().file.string(), 0, "lnss", "at least one [[lnss]] satellite for coverage", "the constellation is empty");
  CoverageResult c;
  c.sites = sceneSites(env.scene());
  c.terrain = terrain != nullptr;
  if (terrain) {
    requireSitesOnTerrain(c.sites, *terrain, env.scene().file.string());
    const auto tt = std::chrono::steady_clock::now();
    applyTerrain(c.sites, *g.occluder, terrain->moon.frame, env.scene().file.string());
    c.terrain_s = secondsSince(tt);
  }
  c.uere_m = uere_m;
  for (const auto& t : trajectories) c.lnss.push_back(t.first);
  c.start = span.start;
  c.step_s = span.step.toSeconds();
  c.epochs = static_cast<std::size_t>(std::floor(span.duration.toSeconds() / c.step_s + 1e-9)) + 1;
  const std::size_t S = trajectories.size(), N = c.epochs;
  // The LNSS positions (MoonInertial) and the Moon's attitude (MoonME -> GCRF axes, which are
  // MoonInertial's) per epoch, once for every site.
  std::vector<Eigen::Vector3d> pos(N * S);
  std::vector<Eigen::Matrix3d> rot(N);
  tbb::parallel_for(std::size_t{0}, N, [&](std::size_t k) {
    const double t = c.step_s * static_cast<double>(k);
    rot[k] = g.tables->moonRotation(t);
    for (std::size_t j = 0; j < S; ++j) pos[k * S + j] = trajectories[j].second.state(span.start + Duration::seconds(t)).position_m;
  });
  const auto t0 = std::chrono::steady_clock::now();
  c.metrics.resize(c.sites.size());
  c.computed.assign(c.sites.size(), 0);
  for (std::size_t i = 0; i < c.sites.size(); ++i)
    c.computed[i] = c.sites[i].named || static_cast<int>(i % static_cast<std::size_t>(std::max(parts, 1))) == part;
  std::vector<std::size_t> named;
  for (std::size_t i = 0; i < c.sites.size(); ++i)
    if (c.sites[i].named) named.push_back(i);
  c.named_series.resize(named.size());
  tbb::parallel_for(std::size_t{0}, c.sites.size(), [&](std::size_t i) {
    if (!c.computed[i]) return;
    const coverage::Site& site = c.sites[i];
    std::vector<coverage::EpochGeometry> series(N);
    for (std::size_t k = 0; k < N; ++k)
      series[k] = coverage::siteGeometry(rot[k] * site.position_me_m, rot[k] * site.enu_me, site.mask_rad,
                                         std::span<const Eigen::Vector3d>(&pos[k * S], S), uere_m, &site);
    c.metrics[i] = coverage::siteMetrics(series, c.step_s);
    if (site.named) {
      const auto at = std::find(named.begin(), named.end(), i) - named.begin();
      c.named_series[static_cast<std::size_t>(at)] = std::move(series);
    }
  });
  c.coverage_s = secondsSince(t0);
  return c;
}

std::string coveragePartText(const CoverageResult& c) {
  json a = json::array();
  for (std::size_t i = 0; i < c.sites.size(); ++i) {
    if (!c.computed[i] || c.sites[i].named) continue;
    const coverage::SiteMetrics& m = c.metrics[i];
    a.push_back({i, m.availability_ge1_percent, m.availability_ge4_percent, m.gdop_mean, m.pdop_mean, m.pdop_median, m.pdop_p95,
                 m.hdop_mean, m.vdop_mean, m.tdop_mean, m.max_outage_s, m.position_error_p95_m});
  }
  return a.dump();
}

void mergeCoverageParts(CoverageResult& c, const std::vector<std::string>& parts) {
  for (const std::string& t : parts)
    for (const json& r : json::parse(t)) {
      const auto i = r.at(0).get<std::size_t>();
      coverage::SiteMetrics& m = c.metrics.at(i);
      double* f[] = {&m.availability_ge1_percent, &m.availability_ge4_percent, &m.gdop_mean, &m.pdop_mean, &m.pdop_median,
                     &m.pdop_p95, &m.hdop_mean, &m.vdop_mean, &m.tdop_mean, &m.max_outage_s, &m.position_error_p95_m};
      for (std::size_t k = 0; k < std::size(f); ++k) *f[k] = r.at(k + 1).get<double>();
      c.computed[i] = 1;
    }
}

json CoverageResult::toJson() const {
  json j;
  j["lnss"] = json::array();
  for (std::size_t i = 0; i < lnss.size(); ++i) j["lnss"].push_back({{"name", lnss[i]}, {"lunar_uere_m", uere_m[i]}});
  j["sites"] = sites.size();
  j["epochs"] = epochs;
  j["step_s"] = step_s;
  j["start_utc"] = start.toIso8601(TimeScale::UTC, 3) + "Z";
  j["terrain"] = terrain ? "dem" : "sphere";
  j["coverage_s"] = coverage_s;
  if (terrain) j["terrain_s"] = terrain_s;
  // Statistics over sites of each metric.
  auto stats = [&](auto get) {
    double lo = 1e300, hi = -1e300, sum = 0.0;
    for (const coverage::SiteMetrics& m : metrics) {
      const double v = get(m);
      lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
    }
    return json{{"mean", sum / static_cast<double>(std::max<std::size_t>(metrics.size(), 1))}, {"min", lo}, {"max", hi}};
  };
  j["over_sites"] = {{"availability_ge1_percent", stats([](const auto& m) { return m.availability_ge1_percent; })},
                     {"availability_ge4_percent", stats([](const auto& m) { return m.availability_ge4_percent; })},
                     {"gdop_mean", stats([](const auto& m) { return m.gdop_mean; })},
                     {"pdop_mean", stats([](const auto& m) { return m.pdop_mean; })},
                     {"pdop_p95", stats([](const auto& m) { return m.pdop_p95; })},
                     {"max_outage_s", stats([](const auto& m) { return m.max_outage_s; })},
                     {"position_error_p95_m", stats([](const auto& m) { return m.position_error_p95_m; })}};
  json named = json::object();
  for (std::size_t i = 0; i < sites.size(); ++i)
    if (sites[i].named) {
      const coverage::SiteMetrics& m = metrics[i];
      named[sites[i].name] = {{"availability_ge1_percent", m.availability_ge1_percent},
                              {"availability_ge4_percent", m.availability_ge4_percent},
                              {"gdop_mean", m.gdop_mean}, {"pdop_mean", m.pdop_mean}, {"pdop_median", m.pdop_median},
                              {"pdop_p95", m.pdop_p95}, {"max_outage_s", m.max_outage_s},
                              {"position_error_p95_m", m.position_error_p95_m}};
    }
  j["named_sites"] = named;
  return j;
}

void checkCoverageScene(const scene::SceneSettings& s, bool terrain) {
  sceneSites(s);  // refuses a scene without users
  if (s.lnss.empty()) throw InputError(s.file.string(), 0, "lnss", "at least one [[lnss]] satellite for coverage", "none");
  timing::builtinClock(s.coverage.clock);  // an unknown [coverage] clock
  if (terrain && s.shapes.moon != scene::ShapesChoice::Moon::Dem)
    throw InputError(s.file.string(), 0, "shapes.moon", "moon = \"dem\" (with moon_dem) for --terrain dem", "the scene's Moon is not a DEM");
}

CoverageRun runCoverage(const Environment& env, const BodyShapes& bodies, bool terrain, int part, int parts) {
  const scene::SceneSettings& s = env.scene();
  const RunSpan span = RunSpan::of(s);
  const SharedGeometry geo = prepareGeometry(env, bodies, OcclusionEngine::Embree, span);
  std::vector<std::pair<std::string, orbit::Trajectory>> trajs;
  for (const auto& o : s.lnss) trajs.emplace_back(o.name, propagateOver(env.lnss(o.name), s, span));
  CoverageRun run;
  const std::vector<double> uere = lnssUere(env, geo, span, trajs, &run.uere_runs_s);
  run.result = computeCoverage(env, geo, span, trajs, uere, terrain ? &bodies : nullptr, part, parts);
  return run;
}

std::string siteLabel(const CoverageResult& c, std::size_t i) {
  return c.sites[i].named ? c.sites[i].name : "grid" + std::to_string(i);
}

json writeCoverage(const CoverageResult& c, const std::filesystem::path& dir, const json& extra) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), 0, "--out", "a folder that can be created", ec.message());
  std::string csv =
      "site,lat_deg,lon_deg,availability_ge1_percent,availability_ge4_percent,gdop_mean,pdop_mean,pdop_median,pdop_p95,"
      "hdop_mean,vdop_mean,tdop_mean,max_outage_s,position_error_p95_m\n";
  char buf[512];
  for (std::size_t i = 0; i < c.sites.size(); ++i) {
    const coverage::Site& s = c.sites[i];
    const coverage::SiteMetrics& m = c.metrics[i];
    std::snprintf(buf, sizeof buf, "%s,%.6f,%.6f,%.4f,%.4f,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.1f,%.5g\n",
                  siteLabel(c, i).c_str(), s.lat_rad / units::kDegree, s.lon_rad / units::kDegree,
                  m.availability_ge1_percent, m.availability_ge4_percent, m.gdop_mean, m.pdop_mean, m.pdop_median, m.pdop_p95,
                  m.hdop_mean, m.vdop_mean, m.tdop_mean, m.max_outage_s, m.position_error_p95_m);
    csv += buf;
  }
  writeFileAtomically(dir / "sites.csv", csv);
  std::size_t n = 0;
  for (const coverage::Site& s : c.sites) {
    if (!s.named) continue;
    const std::vector<coverage::EpochGeometry>& ser = c.named_series[n++];
    std::string o = "utc,t_s,visible,gdop,pdop,hdop,vdop,tdop,position_sigma_m,time_sigma_m\n";
    for (std::size_t k = 0; k < ser.size(); ++k) {
      const coverage::EpochGeometry& e = ser[k];
      const double t = c.step_s * static_cast<double>(k);
      std::snprintf(buf, sizeof buf, "%s,%.3f,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                    ((c.start + Duration::seconds(t)).toIso8601(TimeScale::UTC, 3) + "Z").c_str(), t, e.visible, e.gdop, e.pdop,
                    e.hdop, e.vdop, e.tdop, e.position_sigma_m, e.time_sigma_m);
      o += buf;
    }
    writeFileAtomically(dir / ("series_" + s.name + ".csv"), o);
  }
  json j = c.toJson();
  j.update(extra, /*merge_objects=*/true);
  writeFileAtomically(dir / "summary.json", j.dump(2) + "\n");
  return j;
}

}  // namespace lnss::pipeline
