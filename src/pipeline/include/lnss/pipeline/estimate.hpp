// lnss/pipeline/estimate.hpp — the "estimate" stage: the timing filter over one orbit's
// measurement plan, for one clock and update rate, and its record.
//
//   const timing::TrackingPlan plan = trackingPlanOf(observation.timeline);   // or readPlan()
//   EstimateSettings es;  es.filter.m = 5;
//   const Estimate e = estimate(plan, timing::builtinClock("CSAC"), es);
//   e.toJson()["rms_bias_us"] ...
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "lnss/relativity/proper_time.hpp"
#include "lnss/timing/clock.hpp"
#include "lnss/timing/measurement.hpp"
#include "lnss/timing/run.hpp"
#include "lnss/timing/schedule.hpp"
#include "lnss/visibility/visibility.hpp"

namespace lnss::pipeline {

//! An error model's record (name, sigma and tau of each Gauss-Markov error, the relativity and
//! correlated handling), as every output states it.
nlohmann::json errorModelJson(const timing::ErrorModel& e);

struct EstimateSettings {
  timing::MeasurementSettings measurement;  //!< DLL/FLL, SIS and ephemeris errors
  timing::FilterSettings filter;            //!< m, truth, initial uncertainty, UERE budget
  std::uint64_t seed = 1;                   //!< run i uses seed + i
  std::size_t runs = 1;                     //!< Monte Carlo runs
  double t_pred_s = 60.0;                   //!< [s] the plan's step (for the record)
  void validate() const;                    //!< InputError naming every bad field
};

struct Estimate {
  timing::ClockModel clock;
  EstimateSettings settings;
  timing::MonteCarloResult result;  //!< result.runs.front(): the first run (its series if recorded)
  std::size_t steps = 0;
  //! What the plan carried for the correlated error models (a schedule file has no lines of
  //! sight or relativistic terms; a timeline does).
  bool plan_has_los = false, plan_has_clock_relativity = false, plan_has_shapiro = false;
  /*! The record of `lnss filter` (summary.json) and of every study case: rms_bias_us,
   *  rms_drift_ns_per_s, lunar_uere_m, rms_bias_m, rms_drift_mps (Monte Carlo means),
   *  max_abs_bias_us (max over runs), mean_nees (mean over runs), updates, measurements,
   *  clock, m, seed, runs, true_clock, monte_carlo spreads, first_run, the spans, the clock
   *  model and every setting. */
  nlohmann::json toJson() const;
  //! The first run's series as CSV (t_s, errors, 3-sigma, NEES, satellites used), every k-th step.
  std::string timeseriesCsv(std::size_t every = 1) const;
};

Estimate estimate(const timing::TrackingPlan& plan, const timing::ClockModel& clock, const EstimateSettings& settings);

/*! What a user chooses for one filter run by name (the options of `lnss filter` and the
 *  arguments of Python's lnss.filter): one mapping to EstimateSettings for both front ends. */
struct FilterOptions {
  std::string clock;                        //!< a built-in clock or one of clocks_file
  std::string clocks_file;                  //!< TOML [[clocks]] table; empty: the built-ins
  int m = 0;                                //!< T_meas = m T_pred, >= 1
  std::uint64_t seed = 1;
  int runs = 1;
  std::string true_clock = "paper";         //!< paper or stochastic
  //! A named error model; empty: realistic, or paper when eph_common_to_all_satellites is set
  //! (that option is a variant of the paper's white model).
  std::string error_model;
  std::string correlated_handling = "consider";  //!< consider or white
  int clock_states = 2;
  double step_s = 0.0;                      //!< [s] T_pred; 0: 60 s
  timing::MeasurementSettings measurement;  //!< DLL/FLL, SIS and ephemeris sigmas, range rate
};
//! The filter's settings of `o` (UsageError for m < 1 or an unknown handling; validated).
EstimateSettings estimateSettingsOf(const FilterOptions& o);
//! The clock `o` names, from o.clocks_file or the built-in table.
timing::ClockModel clockOf(const FilterOptions& o);

//! The filter's measurement plan straight from a timeline: the visible rows exactly as
//! schedule.csv holds them (visibility::scheduleRow), so a study case and `lnss filter` on the
//! written schedule see the same numbers.
//! `only`: the measurements of one system alone (a GPS-only plan of a GPS + Galileo timeline).
timing::TrackingPlan trackingPlanOf(const visibility::Timeline& timeline, std::optional<gnss::GnssSystem> only = std::nullopt);

/*! Adds the LNSS clock's relativistic term to the plan: c (tau - TT)_periodic on its grid
 *  (the clock's constant rate against TT, +55 to +59 us/day on the paper's orbits, is taken as
 *  removed by syntonisation before the run, as GPS offsets its satellite clocks' frequency; the
 *  periodic part is what a clock kept on TT by a drift state alone cannot follow). False (plan
 *  unchanged) when the series is not on the plan's grid. */
bool addClockRelativity(timing::TrackingPlan& plan, const relativity::ProperTimeSeries& tau);

//! A schedule file read into a plan, with where its span came from.
struct PlannedSchedule {
  timing::Schedule schedule;
  timing::TrackingPlan plan;
  std::string span_source;  //!< "--duration-s", the summary.json beside it, or its last row
  double step_s = 60.0;
  nlohmann::json provenance() const;  //!< file, SHA-256, format, row counts, start, span source
};
/*! Reads `schedule` (lnss-schedule/3, /2 or /1, strict) and plans it over `duration_s` (> 0), else the
 *  duration_s of the summary.json beside it (`lnss visibility` writes one), else its last row's
 *  t_s; `step_s` is T_pred. InputError naming the file and field on bad input. */
PlannedSchedule readPlan(const std::filesystem::path& schedule, double duration_s, double step_s);

/*! The summary.json of `lnss filter` on a schedule file: e.toJson() with the provenance of the
 *  schedule (in.provenance()), the clock table and which run and steps the time series holds
 *  (every `series_every`-th step of the first run). */
nlohmann::json filterSummary(const Estimate& e, const PlannedSchedule& in, const FilterOptions& o, std::size_t series_every);

}  // namespace lnss::pipeline
