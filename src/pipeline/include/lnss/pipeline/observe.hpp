// lnss/pipeline/observe.hpp — the "observe" stage: one LNSS orbit's visibility timeline.
//
// What every orbit of a run shares (the GPS, Moon, Sun and attitude tables, and one occluder on
// the body meshes) is prepared once; each orbit is then propagated and observed against it.
//
//   const SharedGeometry geo = prepareGeometry(env, bodies, OcclusionEngine::Embree, span);
//   const orbit::Trajectory traj = propagateOver(env.lnss("ELFO"), env.scene(), span);
//   const Observation obs = observe(env, geo, "ELFO", traj, span);
//   writeObservation(obs, "out/elfo", /*with_schedule=*/true, {{"provenance", env.provenance()}});
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/visibility/visibility.hpp"

namespace lnss::pipeline {

//! The span and grid of a run: the scene's [scenario] unless a command overrides it.
struct RunSpan {
  Epoch start;
  Duration duration;
  Duration step;
  Epoch stop() const { return start + duration; }
  static RunSpan of(const scene::SceneSettings& scene) {
    return {scene.scenario.start, scene.scenario.duration, scene.scenario.step};
  }
};

//! What every orbit of a run shares. The occluder's batched query is thread-safe, so one serves
//! orbits observed in parallel.
struct SharedGeometry {
  std::shared_ptr<const visibility::SharedTables> tables;
  std::unique_ptr<shapes::Occluder> occluder;
  double tables_s = 0.0;  //!< [s] wall time of the tables
};
SharedGeometry prepareGeometry(const Environment& env, const BodyShapes& bodies, OcclusionEngine engine, const RunSpan& span);

//! The orbit's trajectory over the span at the scene's [propagation] output step.
orbit::Trajectory propagateOver(const LnssOrbit& orbit, const scene::SceneSettings& scene, const RunSpan& span);

struct ObserveSettings {
  double power_offset_db = 0.0;  //!< added to every GPS transmit power (sensitivity)
  //! Every unblocked line (schedule.csv) or only the trackable ones (enough for the filter).
  visibility::TimelineRows rows = visibility::TimelineRows::Unblocked;
};

struct Observation {
  std::string satellite;
  std::string orbit_model;
  double power_offset_db = 0.0;
  std::string occlusion_engine;
  visibility::Timeline timeline;
  double visibility_s = 0.0;  //!< [s] wall time of the timeline
  /*! The visibility summary (`lnss visibility` and the study's visibility/<orbit>/summary.json):
   *  visible_ge1_percent, visible_ge4_percent, max_ecop_s, step_s, duration_s, gps_satellites,
   *  the exact metrics, the empty-epoch causes, satellite, orbit_model, tx_power_offset_db,
   *  occlusion_engine and stage_times_s. */
  nlohmann::json toJson() const;
};

Observation observe(const Environment& env, const SharedGeometry& geometry, const std::string& satellite,
                    const orbit::Trajectory& trajectory, const RunSpan& span, const ObserveSettings& settings = {});

//! Which files hold the timeline: the CSVs, one columnar HDF5 file, or both.
enum class ObservationFiles { Csv, Hdf5, CsvAndHdf5, Hdf5Compressed };

/*! DIR/intervals.csv, DIR/timeline.csv, DIR/schedule.csv (with_schedule) and/or DIR/observation.h5
 *  (visibility::writeTimelineHdf5), and last DIR/summary.json (obs.toJson() with `extra` merged
 *  in), each through a temporary name and a rename. Creates DIR. Returns the summary. */
nlohmann::json writeObservation(const Observation& obs, const std::filesystem::path& dir, bool with_schedule,
                                const nlohmann::json& extra = nlohmann::json::object(),
                                ObservationFiles files = ObservationFiles::Csv);

}  // namespace lnss::pipeline
