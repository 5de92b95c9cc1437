#include "lnss/pipeline/navigate.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/lunar_force_model.hpp"
#include "lnss/pipeline/estimate.hpp"
#include "lnss/pipeline/lnss_orbit.hpp"
#include "lnss/timing/metrics.hpp"
#include "wall_time.hpp"

#ifndef LNSS_VERSION
#define LNSS_VERSION "0.0.0"
#endif

namespace lnss::pipeline {
namespace {
constexpr double kC = units::kSpeedOfLight_mps;
using nlohmann::json;
}  // namespace

void NavigateSettings::validate() const {
  std::vector<InputError> p;
  if (runs < 1 || runs > 100000) p.emplace_back("navigate", 0, "runs", "1 to 100000 runs", "got " + std::to_string(runs));
  if (gravity_degree < 2 || gravity_degree > 200)
    p.emplace_back("navigate", 0, "gravity_degree", "a degree 2..200 for the filter's field", "got " + std::to_string(gravity_degree));
  if (q_accel_m2ps3 && (!(*q_accel_m2ps3 >= 0.0) || !std::isfinite(*q_accel_m2ps3)))
    p.emplace_back("navigate", 0, "q_accel_m2ps3", "a finite spectral density >= 0 m^2/s^3");
  try {
    nav.validate();
  } catch (const InputError& e) {
    p.push_back(e);
  }
  if (!p.empty()) throw InputError::combine(p);
}

navigation::NavPlan navigationPlanOf(const SharedGeometry& g, const Observation& obs, const orbit::Trajectory& trajectory) {
  const visibility::Timeline& tl = obs.timeline;
  const visibility::SharedTables& tab = *g.tables;
  navigation::NavPlan p;
  p.start = tl.start;
  p.t0_s = 0.0;
  p.step_s = tl.step_s;
  p.n_steps = static_cast<std::size_t>(tl.epochs - 1);
  p.offsets.assign(p.n_steps + 2, 0);
  for (std::size_t k = 0; k <= p.n_steps; ++k) {
    const double t = tl.step_s * static_cast<double>(k);
    p.truth.push_back(trajectory.state(tl.start + Duration::seconds(t)));
    const Eigen::Vector3d earth_from_lnss = -tab.moon.state(t).position_m - p.truth.back().position_m;
    p.earth_direction.push_back(earth_from_lnss.normalized());
  }
  // Rows are sorted by epoch: one pass. The transmitter at transmission (t - range / c, the
  // visibility stage's light time), relative to the Moon at reception: what the LNSS, which
  // flies in MoonInertial, measures its range to.
  for (const visibility::Timeline::Row& r : tl.rows) {
    if (!r.visible) continue;
    const auto k = static_cast<std::size_t>(r.epoch);
    const double t = tl.step_s * static_cast<double>(k);
    const PosVel gps = tab.gps.at(static_cast<std::size_t>(r.sat), t - r.los.range_m / kC);
    const PosVel moon = tab.moon.state(t);
    navigation::NavLine l;
    l.transmitter_m = gps.position_m - moon.position_m;
    l.transmitter_mps = gps.velocity_mps - moon.velocity_mps;
    l.cn0_dbhz = r.los.cn0_dbhz;
    const gnss::GpsSatellite& sat = tl.sats[static_cast<std::size_t>(r.sat)];
    l.prn = static_cast<std::uint8_t>(sat.prn);
    l.system = sat.system;
    p.lines.push_back(l);
    ++p.offsets[k + 1];
  }
  for (std::size_t k = 0; k <= p.n_steps; ++k) p.offsets[k + 1] += p.offsets[k];
  return p;
}

Navigation navigate(const Environment& env, const SharedGeometry& g, const Observation& obs, const orbit::Trajectory& trajectory,
                    const RunSpan& span, const NavigateSettings& s) {
  s.validate();
  const scene::PropagationChoice& pc = env.scene().propagation;
  orbit::ForceModelSettings fs;
  fs.gravity_file = pc.gravity_file;
  fs.degree = s.gravity_degree;
  fs.order = s.gravity_degree;
  fs.earth = pc.earth_third_body;
  fs.sun = pc.sun_third_body;
  fs.srp = false;
  fs.validate();
  const orbit::LunarForceModel model(fs, env.ephemeris(), span.start, span.stop());
  Navigation nav;
  nav.satellite = obs.satellite;
  nav.start = span.start;
  nav.settings = s;
  nav.filter_earth = fs.earth;
  nav.filter_sun = fs.sun;
  const navigation::NavPlan plan = navigationPlanOf(g, obs, trajectory);
  nav.steps = plan.n_steps;
  nav.mismatch = navigation::modelMismatch(plan, model);
  nav.q_accel_m2ps3 = s.q_accel_m2ps3.value_or(nav.mismatch.q_m2ps3);
  const orbit::PropagatorSettings ps = propagatorSettings(pc);  // the filter's steps: propagateTo, RKF7(8)
  const navigation::NavDynamics dyn(model, s.nav.clock, nav.q_accel_m2ps3, ps);
  const auto t0 = std::chrono::steady_clock::now();
  nav.result = navigation::navigationMonteCarlo(plan, dyn, s.nav, s.seed, s.runs);
  nav.seconds_per_run = secondsSince(t0) / s.runs;
  return nav;
}

json Navigation::toJson() const {
  const navigation::NavMonteCarlo& r = result;
  const navigation::NavSettings& ns = settings.nav;
  timing::UereBudget paper;  // the paper's s_eph = 3 m
  timing::UereBudget ours = paper;
  ours.ephemeris_sigma_m = r.rms_position_m;
  const double clock_m = r.rms_clock_bias_m;
  json seeds = json::array();
  for (const navigation::NavRunResult& x : r.runs) seeds.push_back(x.seed);
  return {{"satellite", satellite},
          {"rms_position_m", r.rms_position_m},
          {"rms_velocity_mps", r.rms_velocity_mps},
          {"rms_clock_bias_us", r.rms_clock_bias_m / kC * 1e6},
          {"position_error_p68_m", r.position_p68_m},
          {"position_error_p95_m", r.position_p95_m},
          {"position_error_p997_m", r.position_p997_m},
          {"rms_along_earth_m", r.rms_along_earth_m},
          {"rms_across_earth_m", r.rms_across_earth_m},
          {"mean_nees", r.mean_nees},
          {"nees_dof", navigation::kNavStates},
          {"mean_nis_per_dof", r.mean_nis},
          {"runs", r.runs.size()},
          {"seeds", seeds},
          {"steps", steps},
          {"updates", r.runs.empty() ? 0 : r.runs.front().updates},
          {"measurements", r.runs.empty() ? 0 : r.runs.front().measurements},
          {"seconds_per_run", seconds_per_run},
          {"lunar_uere_m",
           {{"navigation", timing::lunarUere_m(clock_m, ours)},
            {"with_paper_3m_ephemeris", timing::lunarUere_m(clock_m, paper)},
            {"note", "sqrt(s_clk^2 + 0.15^2 + s_eph^2 + 0.1^2), s_clk this filter's RMS clock bias; s_eph its RMS "
                     "position error (with_paper_3m_ephemeris: the same clock with the paper's s_eph = 3 m). The along-Earth position error and the clock bias are nearly one error (every signal arrives from within a few degrees of the Earth), so a user looking along the Earth direction sees much less than this sum"}}},
          {"filter_model",
           {{"gravity_degree", settings.gravity_degree},
            {"earth_third_body", filter_earth},
            {"sun_third_body", filter_sun},
            {"q_accel_m2ps3", q_accel_m2ps3},
            {"q_accel_source", settings.q_accel_m2ps3 ? "given" : "measured model mismatch"},
            {"mismatch_sigma_mps2", mismatch.sigma_mps2},
            {"mismatch_tau_s", mismatch.tau_s}}},
          {"settings",
           {{"clock", ns.clock.name},
            {"true_clock", ns.truth == timing::TruthModel::Paper ? "paper" : "stochastic"},
            {"m", ns.m},
            {"initial_position_sigma_m", ns.initial_position_sigma_m},
            {"initial_velocity_sigma_mps", ns.initial_velocity_sigma_mps},
            {"initial_bias_sigma_m", ns.initial_bias_sigma_m},
            {"settle_s", ns.settle_s},
            {"use_range_rate", ns.measurement.use_range_rate},
            {"error_model", errorModelJson(ns.measurement.errors)}}}};
}

orbit::OemFile navigationSolutionOem(const Navigation& nav, double covariance_step_s, const Epoch& creation, const std::string& version) {
  if (nav.result.runs.empty() || nav.result.runs.front().series.t_s.empty())
    throw InputError("navigation", 0, "series", "a run that kept its series (record_timeseries) for the solution OEM");
  const navigation::NavSeries& s = nav.result.runs.front().series;
  orbit::OemSegment seg;
  orbit::OemMetadata& m = seg.metadata;
  m.comments = {"lnss navigate: the EKF solution of run 1 (seed " + std::to_string(nav.result.runs.front().seed) + "), " +
                std::to_string(nav.settings.gravity_degree) + "x" + std::to_string(nav.settings.gravity_degree) +
                " filter field; covariance of position and velocity from the filter"};
  m.object_name = nav.satellite;
  m.object_id = "LNSS-" + nav.satellite;
  m.center_name = "MOON";
  m.ref_frame = "ICRF";
  m.time_system = TimeScale::UTC;
  m.start_time = nav.start + Duration::seconds(s.t_s.front());
  m.stop_time = nav.start + Duration::seconds(s.t_s.back());
  m.interpolation = "HERMITE";
  m.interpolation_degree = 3;
  const double step_s = s.t_s.size() > 1 ? s.t_s[1] - s.t_s[0] : 1.0;
  const std::size_t every = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(covariance_step_s / step_s)));
  for (std::size_t k = 0; k < s.t_s.size(); ++k) {
    const auto& x = s.estimate_rv[k];
    const Epoch t = nav.start + Duration::seconds(s.t_s[k]);
    seg.lines.push_back({t, {{x[0], x[1], x[2]}, {x[3], x[4], x[5]}}, std::nullopt});
    if (k % every != 0) continue;
    orbit::OemCovariance c;
    c.epoch = t;
    c.cov_ref_frame = "ICRF";
    for (int i = 0, n = 0; i < 6; ++i)
      for (int j = 0; j <= i; ++j) c.covariance_si(i, j) = c.covariance_si(j, i) = s.covariance_rv[k][static_cast<std::size_t>(n++)];
    seg.covariances.push_back(std::move(c));
  }
  orbit::OemFile f = orbit::makeOem({std::move(seg)}, "lnss " LNSS_VERSION, creation);
  f.header.version = version;
  return f;
}

json writeNavigation(const Navigation& nav, const std::filesystem::path& dir, const json& extra,
                     const std::optional<SolutionOutput>& solution) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), 0, "--out", "a folder that can be created", ec.message());
  if (!nav.result.runs.empty()) {
    const navigation::NavSeries& s = nav.result.runs.front().series;
    std::string csv =
        "t_s,dx_m,dy_m,dz_m,position_3sigma_m,along_earth_m,velocity_error_mps,velocity_3sigma_mps,bias_error_m,"
        "bias_3sigma_m,nees,measurements\n";
    char buf[512];
    for (std::size_t k = 0; k < s.t_s.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", s.t_s[k],
                    s.position_error_m[k][0], s.position_error_m[k][1], s.position_error_m[k][2], s.position_3sigma_m[k],
                    s.along_earth_m[k], s.velocity_error_mps[k], s.velocity_3sigma_mps[k], s.bias_error_m[k],
                    s.bias_3sigma_m[k], s.nees[k], s.measurements[k]);
      csv += buf;
    }
    writeFileAtomically(dir / "timeseries.csv", csv);
  }
  json j = nav.toJson();
  j.update(extra, /*merge_objects=*/true);
  if (solution) {
    orbit::OemWriteOptions wo;
    wo.format = solution->oem.format;
    const std::filesystem::path oem = dir / (solution->oem.format == orbit::OemFormat::Xml ? "solution.xml" : "solution.oem");
    orbit::writeOem(oem.string(), navigationSolutionOem(nav, solution->covariance_step_s, solution->creation, solution->oem.version), wo);
    j["solution_oem"] = oem.filename().string();
  }
  writeFileAtomically(dir / "summary.json", j.dump(2) + "\n");
  return j;
}

}  // namespace lnss::pipeline
