// lnss/pipeline/navigate.hpp — the "navigate" stage: orbit determination of one LNSS satellite
// from the signals its visibility timeline found trackable (navigation/nav_filter.hpp).
//
// The truth is the scene's own trajectory (its [propagation] force model); the filter flies a
// lower-fidelity model, as orbit determination does: the scene's lunar field truncated to
// `gravity_degree` (default 8 x 8) with the Earth and Sun as point masses and no solar
// pressure. Its unmodelled acceleration is measured along the true orbit (navigation::
// modelMismatch) and becomes the filter's process noise unless `q_accel_m2ps3` is given.
//
//   const Observation obs = observe(env, geo, "ELFO", traj, span, {.rows = TimelineRows::Trackable});
//   const Navigation nav = navigate(env, geo, obs, traj, span, NavigateSettings{});
//   writeNavigation(nav, "out/nav", {{"provenance", env.provenance()}});
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "lnss/navigation/nav_run.hpp"
#include "lnss/orbit/oem.hpp"
#include "lnss/pipeline/observe.hpp"
#include "lnss/pipeline/products.hpp"

namespace lnss::pipeline {

struct NavigateSettings {
  navigation::NavSettings nav{};  //!< measurement and error model, clock, initial errors, settling
  int runs = 1;                   //!< Monte Carlo runs (seeds seed .. seed + runs - 1)
  std::uint64_t seed = 1;
  int gravity_degree = 8;         //!< the filter's lunar field (degree = order)
  std::optional<double> q_accel_m2ps3;  //!< the filter's unmodelled-acceleration density; empty: measured
  void validate() const;          //!< InputError naming the field
};

struct Navigation {
  std::string satellite;
  Epoch start;                 //!< the epoch of the series' t_s = 0 (the span's start)
  NavigateSettings settings;
  bool filter_earth = true, filter_sun = true;  //!< the filter model's third bodies (the scene's)
  navigation::ModelMismatch mismatch;  //!< of the filter model along the true orbit
  double q_accel_m2ps3 = 0.0;          //!< used
  navigation::NavMonteCarlo result;
  double seconds_per_run = 0.0;        //!< [s] wall time of the runs / runs (they run in parallel)
  std::size_t steps = 0;
  /*! DIR/summary.json of `lnss navigate`: rms_position_m, rms_velocity_mps, rms_clock_bias_us,
   *  position_error_p68_m / p95 / p997, rms_along_earth_m, rms_across_earth_m, mean_nees,
   *  mean_nis, runs, seeds, the filter model and its measured mismatch, settings, and the lunar
   *  UERE with the navigation solution's ephemeris error beside the paper's 3 m. */
  nlohmann::json toJson() const;
};

//! The navigation plan of an observation: its visible rows with their transmitters' states (from
//! the shared tables, at transmission, relative to the Moon at reception) and the true states.
navigation::NavPlan navigationPlanOf(const SharedGeometry& geometry, const Observation& obs, const orbit::Trajectory& trajectory);

Navigation navigate(const Environment& env, const SharedGeometry& geometry, const Observation& obs,
                    const orbit::Trajectory& trajectory, const RunSpan& span, const NavigateSettings& settings);

/*! The first run's solution as a CCSDS OEM segment: the estimated states at every step (CENTER
 *  MOON, REF_FRAME ICRF, i.e. MoonInertial; UTC) and the filter's 6 x 6 position-velocity
 *  covariance (COV_REF_FRAME ICRF) every `covariance_step_s` (rounded to whole steps), in OEM
 *  `version` ("2.0" or "3.0"). InputError if the run kept no series. */
orbit::OemFile navigationSolutionOem(const Navigation& nav, double covariance_step_s, const Epoch& creation,
                                     const std::string& version = "2.0");

/*! DIR/summary.json (nav.toJson() with `extra` merged) and DIR/timeseries.csv (the first run:
 *  t_s, position error MoonInertial x/y/z and its 3 sigma, along-Earth error, velocity error and
 *  3 sigma, clock-bias error and 3 sigma, NEES, measurements), each written atomically; with
 *  `solution` also DIR/solution.oem (navigationSolutionOem, in its format). */
struct SolutionOutput {
  double covariance_step_s = 3600.0;  //!< [s] a covariance matrix every this often
  OemOutput oem;                      //!< version and KVN / XML
  Epoch creation;                     //!< CREATION_DATE
};
nlohmann::json writeNavigation(const Navigation& nav, const std::filesystem::path& dir,
                               const nlohmann::json& extra = nlohmann::json::object(),
                               const std::optional<SolutionOutput>& solution = std::nullopt);

}  // namespace lnss::pipeline
