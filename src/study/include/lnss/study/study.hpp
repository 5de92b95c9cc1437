// lnss/study/study.hpp — the paper's case study: every orbit x clock x update rate x seed.
//
// Stages (DESIGN.md): per orbit, once — propagate the LNSS orbit, build the visibility timeline
// (geometry is shared by every clock and rate of that orbit); per case — the timing filter on
// that orbit's measurement plan. Each finished case is written to DIR/cases/<case>.json at once
// (temporary name + rename), so an interrupted study resumes (`resume`) by skipping the cases on
// disk whose fingerprint (scene file SHA-256, settings, version) matches; a failing case is
// recorded with its parameters and the others go on. results.json holds only deterministic
// content (no timings, sorted by orbit, clock, m, seed), so a run split over MPI ranks gives the
// same file as a serial one; timings go to DIR/study_log.json.
//
//   StudySettings st;  st.out = "out/study";
//   StudyRunner runner(scene, st);
//   runner.runOrbits(runner.orbitNames());     // or a subset (one MPI rank's share)
//   runner.finish();                           // results.json, tables.md, plots/, report.html
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lnss/orbit/trajectory.hpp"
#include "lnss/scene/scene.hpp"
#include "lnss/shapes/occluder.hpp"
#include "lnss/timing/clock.hpp"
#include "lnss/timing/run.hpp"

namespace lnss::pipeline {
class Environment;
struct SharedGeometry;
struct BodyShapes;
}

namespace lnss::study {

struct StudySettings {
  std::filesystem::path out;                  //!< output folder
  std::vector<std::string> orbits;            //!< LNSS names (empty: all of the scene)
  std::vector<std::string> clocks;            //!< clock names (empty: the paper's five)
  std::vector<int> m = {1, 5, 30, 60};        //!< T_meas = m T_pred
  int seeds = 1;                              //!< Monte Carlo runs per case (seed, seed+1, ...)
  std::uint64_t seed = 1;                     //!< first seed
  timing::TruthModel truth = timing::TruthModel::Paper;
  int jobs = 0;                               //!< worker threads (0: all cores)
  bool resume = false;
  bool write_schedules = false;               //!< DIR/visibility/<orbit>/schedule.csv (~160 MB each)
  bool plots = true;                          //!< gnuplot figures and the report
  //! A named error model (timing/error_model.hpp: paper, gps, ephemeris, relativity-ignored,
  //! realistic) instead of the scene's [error_model]; empty: the scene's.
  std::string error_model;
  /*! Also every named error model, cumulatively, at m = 5 (else the first m) with the first
   *  seed: results.json "reconciliation" and the table that sets ours beside the paper's
   *  Table 4 one error source at a time. */
  bool reconcile = true;
  /*! Orbit determination per orbit and clock (pipeline::navigate, one run, the first seed): its
   *  RMS position error becomes the LNSS ephemeris error of a timing case at m = 5 (else the
   *  first m) in place of the assumed 3 m (results.json "navigation", a table beside the
   *  paper's assumption). */
  bool navigate = false;
  /*! In a scene with Galileo, every orbit and clock also at m = 5 (else the first m) with the
   *  first seed on the GPS measurements alone: results.json "gnss_comparison", the table and
   *  figure of GPS only against GPS + Galileo (the study's own cases use both). */
  //! Throws InputError naming the field (unknown orbit, clock or error model, m < 1, seeds < 1, no out).
  void validate(const scene::SceneSettings& scene) const;
};

//! One case's identity.
struct CaseKey {
  std::string orbit, clock;
  int m = 1;
  std::uint64_t seed = 1;
  std::string errors;      //!< a reconciliation case's named error model; empty: the study's
  //! A GNSS-comparison case: the GPS measurements alone of a GPS + Galileo scene.
  bool gps_only = false;
  //! A navigated case: the LNSS ephemeris error from this orbit's navigation filter (--navigate).
  bool navigated = false;
  //! "ELFO_CSAC_m5_s1", reconciliation "ELFO_CSAC_m5_s1_gps", comparison "ELFO_CSAC_m5_s1_gps-only",
  //! navigated "ELFO_CSAC_m5_s1_nav"
  std::string id() const;
};

//! Progress callback: cases done, cases total, a line of text for logs.
using ProgressFn = std::function<void(std::size_t done, std::size_t total, const std::string& what)>;

class StudyRunner {
 public:
  StudyRunner(const scene::SceneSettings& scene, StudySettings settings, ProgressFn progress = {});
  ~StudyRunner();
  const std::vector<std::string>& orbitNames() const { return orbits_; }
  const std::vector<CaseKey>& cases() const { return cases_; }
  /*! Runs every case of these orbits (resume: skips finished ones); writes cases/ and
   *  visibility/<orbit>/. Returns the case records it has (run now or read back).
   *  `orbits_done` (if set) is called once, from a worker thread, as soon as every orbit to
   *  run has passed its orbit stage (propagation, visibility; or failed), before the last
   *  filter runs end: trajectories(), bodies() and geometry() are complete then and no longer
   *  written, so pictures can be drawn beside the filter runs. Not called when no orbit runs. */
  std::vector<nlohmann::json> runOrbits(const std::vector<std::string>& orbits,
                                        const std::function<void()>& orbits_done = {});
  /*! Merges the records of every case (`records`: all of them, e.g. gathered from MPI ranks)
   *  into results.json and writes tables.md, plots/ and report.html. `before_report` (if
   *  set) runs after the plots and before report.html is written (the caller's renders, which
   *  the report lists, finish there). Returns results.json. */
  nlohmann::json finish(const std::vector<nlohmann::json>& records, const std::function<void()>& before_report = {});
  //! Per-stage wall times of this process so far [s] (for study_log.json).
  nlohmann::json stageTimes() const;
  //! The Environment the study runs in (built from its scene).
  const pipeline::Environment& environment() const;
  //! The body meshes the study's lines of sight use (built on first use: runOrbits builds them).
  const pipeline::BodyShapes& bodies();
  //! The LNSS trajectories (MoonInertial) this process propagated in runOrbits, by name,
  //! kept when the study draws its figures (the renders reuse them); else empty.
  const std::map<std::string, orbit::Trajectory>& trajectories() const;
  //! The occluder runOrbits built on bodies() (its batched queries are thread-safe), or null
  //! before runOrbits has built one (all cases resumed).
  const shapes::Occluder* occluder() const;
  //! The shared geometry (tables over the study's span, the occluder) runOrbits built, or null
  //! before it has built one.
  const pipeline::SharedGeometry* geometry() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> orbits_;
  std::vector<CaseKey> cases_;
};

}  // namespace lnss::study
