#include "lnss/pipeline/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lnss/core/error.hpp"
#include "lnss/core/read_file.hpp"
#include "lnss/core/units.hpp"
#include "lnss/pipeline/environment.hpp"

#ifndef LNSS_VERSION
#define LNSS_VERSION "0.0.0"
#endif

namespace lnss::pipeline {
namespace {
using nlohmann::json;

// Metres of clock bias as microseconds, m/s of drift as ns/s (the record's units).
double toUs(double m) { return m / units::kSpeedOfLight_mps / units::kMicrosecond; }
double toNsPerS(double mps) { return mps / units::kSpeedOfLight_mps / units::kNanosecond; }
double same(double v) { return v; }

json spreadJson(const timing::Spread& s, double (*conv)(double)) {
  return {{"mean", conv(s.mean)}, {"std", conv(s.std)}, {"min", conv(s.min)}, {"max", conv(s.max)}};
}

}  // namespace

json errorModelJson(const timing::ErrorModel& e) {
  return {{"name", e.name},
          {"gps_range", {{"sigma_m", e.gps_range_m.sigma}, {"tau_s", e.gps_range_m.tau_s}}},
          {"lnss_position", {{"sigma_m", e.lnss_position_m.sigma}, {"tau_s", e.lnss_position_m.tau_s}}},
          {"galileo_range", {{"sigma_m", e.galileo_range_m.sigma}, {"tau_s", e.galileo_range_m.tau_s}}},
          {"ggto", {{"sigma_m", e.ggto_m.sigma}, {"tau_s", e.ggto_m.tau_s}}},
          {"relativity", std::string(timing::toString(e.relativity))},
          {"correlated_handling", std::string(timing::toString(e.handling))}};
}

void EstimateSettings::validate() const {
  measurement.validate();
  filter.validate();
  if (runs < 1) throw InputError("estimate", 0, "runs", "at least one run");
  if (!(t_pred_s > 0)) throw InputError("estimate", 0, "t_pred_s", "a step > 0 s");
}

Estimate estimate(const timing::TrackingPlan& plan, const timing::ClockModel& clock, const EstimateSettings& s) {
  s.validate();
  Estimate e;
  e.clock = clock;
  e.settings = s;
  e.steps = plan.n_steps;
  e.plan_has_los = !plan.los_unit.empty();
  e.plan_has_clock_relativity = !plan.clock_relativity_m.empty();
  e.plan_has_shapiro = !plan.shapiro_m.empty();
  e.result = timing::monteCarlo(plan, clock, s.measurement, s.filter, s.seed, s.runs);
  return e;
}

EstimateSettings estimateSettingsOf(const FilterOptions& o) {
  if (o.m < 1) throw UsageError("--m: expected an integer >= 1, got " + std::to_string(o.m));
  EstimateSettings es;
  es.measurement = o.measurement;
  const std::string model = !o.error_model.empty()                          ? o.error_model
                            : o.measurement.eph_common_to_all_satellites ? "paper"
                                                                          : "realistic";
  es.measurement.errors = timing::ErrorModel::named(model);
  if (o.correlated_handling == "white") es.measurement.errors.handling = timing::CorrelatedHandling::White;
  else if (o.correlated_handling != "consider")
    throw UsageError("--correlated-handling: expected consider or white, got '" + o.correlated_handling + "'");
  es.filter.clock_states = o.clock_states;
  es.filter.m = o.m;
  if (o.true_clock == "stochastic") es.filter.truth = timing::TruthModel::Stochastic;
  else if (o.true_clock == "paper") es.filter.truth = timing::TruthModel::Paper;
  else throw UsageError("--true-clock: expected paper or stochastic, got '" + o.true_clock + "'");
  es.seed = o.seed;
  if (o.runs < 1) throw UsageError("--runs: expected an integer >= 1, got " + std::to_string(o.runs));
  es.runs = static_cast<std::size_t>(o.runs);
  es.t_pred_s = o.step_s > 0 ? o.step_s : 60.0;
  es.validate();
  return es;
}

timing::ClockModel clockOf(const FilterOptions& o) {
  return timing::findClock(o.clocks_file.empty() ? timing::builtinClocks() : timing::readClockTable(o.clocks_file),
                           o.clock);
}

json Estimate::toJson() const {
  const timing::MonteCarloResult& mc = result;
  const timing::RunResult& first = mc.runs.front();
  double max_abs_bias_m = 0.0, nees = 0.0;
  for (const timing::RunResult& r : mc.runs) {
    max_abs_bias_m = std::max(max_abs_bias_m, r.max_abs_bias_m);
    nees += r.mean_nees;
  }
  nees /= static_cast<double>(mc.runs.size());
  const timing::MeasurementSettings& ms = settings.measurement;
  const timing::FilterSettings& fs = settings.filter;
  json j;
  j["clock"] = clock.name;
  j["m"] = fs.m;
  j["seed"] = settings.seed;
  j["runs"] = settings.runs;
  j["true_clock"] = fs.truth == timing::TruthModel::Stochastic ? "stochastic" : "paper";
  j["error_model"] = ms.errors.name;
  j["clock_states"] = fs.clock_states;
  j["rms_bias_us"] = toUs(mc.rms_bias_m.mean);
  j["rms_drift_ns_per_s"] = toNsPerS(mc.rms_drift_mps.mean);
  j["lunar_uere_m"] = mc.lunar_uere_m.mean;
  j["rms_bias_m"] = mc.rms_bias_m.mean;
  j["rms_drift_mps"] = mc.rms_drift_mps.mean;
  j["max_abs_bias_us"] = toUs(max_abs_bias_m);
  j["mean_nees"] = nees;
  j["updates"] = first.updates;
  j["measurements"] = first.measurements;
  j["monte_carlo"] = {{"rms_bias_us", spreadJson(mc.rms_bias_m, toUs)},
                      {"rms_drift_ns_per_s", spreadJson(mc.rms_drift_mps, toNsPerS)},
                      {"lunar_uere_m", spreadJson(mc.lunar_uere_m, same)}};
  j["first_run"] = {{"seed", first.seed},
                    {"rms_bias_us", toUs(first.rms_bias_m)},
                    {"rms_drift_ns_per_s", toNsPerS(first.rms_drift_mps)},
                    {"lunar_uere_m", first.lunar_uere_m},
                    {"max_abs_bias_error_us", toUs(first.max_abs_bias_m)},
                    {"mean_nees", first.mean_nees},
                    {"measurement_updates", first.updates},
                    {"measurements_used", first.measurements}};
  j["t_pred_s"] = settings.t_pred_s;
  j["t_meas_s"] = settings.t_pred_s * fs.m;
  j["duration_s"] = static_cast<double>(steps) * settings.t_pred_s;
  j["steps"] = steps;
  j["clock_model"] = {{"name", clock.name}, {"h0_s", clock.h0}, {"h_m1", clock.h_m1},
                      {"h_m2_per_s", clock.h_m2}, {"tdev_per_day_s", clock.tdev_per_day_s}};
  j["settings"] = {
      {"measurement",
       {{"dll_bandwidth_hz", ms.dll_bandwidth_hz}, {"dll_spacing_chips", ms.dll_spacing_chips},
        {"dll_integration_s", ms.dll_integration_s}, {"fll_bandwidth_hz", ms.fll_bandwidth_hz},
        {"fll_integration_s", ms.fll_integration_s}, {"fll_f_factor", ms.fll_f_factor},
        {"sis_range_sigma_m", ms.sis_range_sigma_m}, {"sis_rate_sigma_mps", ms.sis_rate_sigma_mps},
        {"eph_sigma_m", ms.eph_sigma_m}, {"eph_velocity_sigma_mps", ms.eph_velocity_sigma_mps},
        {"use_range_rate", ms.use_range_rate},
        {"eph_common_to_all_satellites", ms.eph_common_to_all_satellites}}},
      {"error_model", [&] {
         json em = errorModelJson(ms.errors);
         em["plan_has_lines_of_sight"] = plan_has_los;
         em["plan_has_clock_relativity"] = plan_has_clock_relativity;
         em["plan_has_shapiro"] = plan_has_shapiro;
         return em;
       }()},
      {"filter",
       {{"initial_bias_sigma_m", fs.initial_bias_sigma_m}, {"initial_drift_sigma_mps", fs.initial_drift_sigma_mps},
        {"clock_states", fs.clock_states},
        {"initial_drift_rate_sigma_mps2", fs.initial_drift_rate_sigma_mps2},
        {"drift_rate_q_m2ps5", fs.drift_rate.q_m2ps5},
        {"joseph_form", true}}},
      {"uere",
       {{"group_delay_sigma_m", fs.uere.group_delay_sigma_m}, {"ephemeris_sigma_m", fs.uere.ephemeris_sigma_m},
        {"receiver_sigma_m", fs.uere.receiver_sigma_m}}}};
  return j;
}

std::string Estimate::timeseriesCsv(std::size_t every) const {
  std::string csv = "t_s,bias_error_m,drift_error_mps,bias_3sigma_m,drift_3sigma_mps,nees,satellites_used\n";
  const timing::TimeSeries& ts = result.runs.front().series;
  csv.reserve(ts.t_s.size() / std::max<std::size_t>(every, 1) * 100 + 100);
  char buf[256];
  for (std::size_t k = 0; k < ts.t_s.size(); k += std::max<std::size_t>(every, 1)) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", ts.t_s[k], ts.bias_error_m[k],
                  ts.drift_error_mps[k], ts.bias_3sigma_m[k], ts.drift_3sigma_mps[k], ts.nees[k], ts.satellites_used[k]);
    csv += buf;
  }
  return csv;
}

timing::TrackingPlan trackingPlanOf(const visibility::Timeline& tl, std::optional<gnss::GnssSystem> only) {
  timing::Schedule s;
  s.file = "timeline";
  s.start = tl.start;
  std::vector<std::array<float, 3>> los;
  std::vector<float> shapiro;
  const auto kept = [&](const visibility::Timeline::Row& r) {
    return r.visible && (!only || tl.sats[static_cast<std::size_t>(r.sat)].system == *only);
  };
  // Sized first: ~0.6 M rows for 61 days, which push_back would copy through ~20 doublings.
  const auto n = static_cast<std::size_t>(std::count_if(tl.rows.begin(), tl.rows.end(), kept));
  s.rows.reserve(n);
  los.reserve(n);
  shapiro.reserve(n);
  for (const visibility::Timeline::Row& r : tl.rows)
    if (kept(r)) {
      s.rows.push_back(visibility::scheduleRow(tl, r));
      los.push_back(r.los.los_unit);
      shapiro.push_back(r.los.shapiro_m);
    }
  timing::TrackingPlan p = timing::trackingPlan(s, tl.step_s, tl.duration_s);
  // The rows the plan kept, in order (all of them: a timeline's rows lie on its grid and span).
  if (p.rows_off_grid == 0 && p.rows_after_span == 0) {
    p.los_unit = std::move(los);
    p.shapiro_m = std::move(shapiro);
  }
  return p;
}

bool addClockRelativity(timing::TrackingPlan& plan, const relativity::ProperTimeSeries& tau) {
  if (tau.tau_minus_tt_periodic_s.size() != plan.n_steps + 1 || std::abs(tau.step.toSeconds() - plan.step_s) > 1e-9)
    return false;
  plan.clock_relativity_m.resize(plan.n_steps + 1);
  for (std::size_t k = 0; k <= plan.n_steps; ++k)
    plan.clock_relativity_m[k] = units::kSpeedOfLight_mps * tau.tau_minus_tt_periodic_s[k];
  return true;
}

PlannedSchedule readPlan(const std::filesystem::path& schedule, double duration_s, double step_s) {
  PlannedSchedule p;
  p.schedule = timing::readSchedule(schedule.string());
  p.step_s = step_s;
  p.span_source = "--duration-s";
  const std::filesystem::path side = schedule.parent_path() / "summary.json";
  if (!(duration_s > 0) && std::filesystem::exists(side)) {
    json j;
    try {
      j = json::parse(readFileText(side, "the visibility summary beside the schedule"));
    } catch (const json::exception& e) {
      throw InputError(side.string(), 0, "", "valid JSON (the visibility summary)", e.what());
    }
    if (!j.contains("duration_s") || !j["duration_s"].is_number() || !(j["duration_s"].get<double>() > 0))
      throw InputError(side.string(), 0, "duration_s", "a number > 0 (or pass --duration-s)");
    duration_s = j["duration_s"].get<double>();
    p.span_source = side.string();
  }
  if (!(duration_s > 0)) {
    if (p.schedule.rows.empty())
      throw InputError(schedule.string(), 0, "t_s", "at least one row, or --duration-s", "the schedule has no rows");
    duration_s = p.schedule.rows.back().t_s;
    p.span_source = "last row of the schedule";
  }
  p.plan = timing::trackingPlan(p.schedule, step_s, duration_s);
  if (p.plan.n_steps == 0)
    throw UsageError("the span (" + std::to_string(duration_s) + " s) is shorter than one step");
  return p;
}

json PlannedSchedule::provenance() const {
  std::size_t visible_rows = 0;
  for (const auto& r : schedule.rows) visible_rows += r.visible;
  return {{"schedule", schedule.file},
          {"schedule_sha256", sha256File(schedule.file)},
          {"schedule_format", schedule.format},
          {"schedule_rows", schedule.rows.size()},
          {"visible_rows", visible_rows},
          {"visible_rows_off_grid", plan.rows_off_grid},
          {"visible_rows_after_span", plan.rows_after_span},
          {"start_utc", schedule.start ? schedule.start->toIso8601(TimeScale::UTC, 3) : std::string()},
          {"span_source", span_source},
          {"lnss_version", LNSS_VERSION}};
}

json filterSummary(const Estimate& e, const PlannedSchedule& in, const FilterOptions& o, std::size_t series_every) {
  json s = e.toJson();
  s["provenance"] = in.provenance();
  s["provenance"]["clocks_file"] = o.clocks_file.empty() ? std::string("built-in (paper Table 2)") : o.clocks_file;
  s["provenance"]["timeseries"] =
      "first run (seed " + std::to_string(o.seed) + "), every " + std::to_string(series_every) + " step(s)";
  return s;
}

}  // namespace lnss::pipeline
