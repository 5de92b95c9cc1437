#include "lnss/pipeline/observe.hpp"

#include <chrono>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "wall_time.hpp"

namespace lnss::pipeline {

SharedGeometry prepareGeometry(const Environment& env, const BodyShapes& bodies, OcclusionEngine engine, const RunSpan& span) {
  SharedGeometry g;
  const auto t0 = std::chrono::steady_clock::now();
  // GPS, then the scene's Galileo satellites (none unless [constellation] systems lists Galileo).
  std::vector<gnss::GpsSatellite> sats = env.gps();
  sats.insert(sats.end(), env.galileo().begin(), env.galileo().end());
  const visibility::TableSources src{env.gpsOrbits(), std::move(sats), env.ephemeris(), env.frames(), bodies.earth.frame,
                                     bodies.moon.frame, env.galileoOrbits()};
  g.tables = std::make_shared<const visibility::SharedTables>(src, span.start, span.stop());
  g.tables_s = secondsSince(t0);
  g.occluder = makeOccluder(engine, bodies);
  return g;
}

orbit::Trajectory propagateOver(const LnssOrbit& orbit, const scene::SceneSettings& scene, const RunSpan& span) {
  return orbit.propagate(span.start, span.stop(), scene.propagation.output_step);
}

Observation observe(const Environment& env, const SharedGeometry& g, const std::string& satellite,
                    const orbit::Trajectory& trajectory, const RunSpan& span, const ObserveSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  visibility::VisibilitySettings vs;
  vs.power_offset_db = s.power_offset_db;
  const visibility::VisibilityModel model(g.tables, trajectory, env.linkBudget(), vs);
  Observation o;
  o.satellite = satellite;
  o.orbit_model = env.lnss(satellite).model();
  o.power_offset_db = s.power_offset_db;
  o.occlusion_engine = std::string(g.occluder->name());
  o.timeline = visibility::computeTimeline(model, *g.occluder, span.step.toSeconds(), span.duration.toSeconds(), s.rows);
  o.timeline.times.tables_s = g.tables_s;
  o.visibility_s = secondsSince(t0);
  return o;
}

nlohmann::json Observation::toJson() const {
  nlohmann::json j = visibility::summaryJson(timeline);
  j["satellite"] = satellite;
  j["orbit_model"] = orbit_model;
  j["tx_power_offset_db"] = power_offset_db;
  j["occlusion_engine"] = occlusion_engine;
  j["stage_times_s"]["tables"] = timeline.times.tables_s;
  j["stage_times_s"]["visibility"] = visibility_s;
  return j;
}

nlohmann::json writeObservation(const Observation& obs, const std::filesystem::path& dir, bool with_schedule,
                                const nlohmann::json& extra, ObservationFiles files) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), 0, "--out", "a folder that can be created", ec.message());
  const auto t0 = std::chrono::steady_clock::now();
  if (files == ObservationFiles::Csv || files == ObservationFiles::CsvAndHdf5) visibility::writeTimelineFiles(obs.timeline, dir, with_schedule);
  if (files != ObservationFiles::Csv)
    visibility::writeTimelineHdf5(obs.timeline, dir / "observation.h5", with_schedule, files == ObservationFiles::Hdf5Compressed);
  nlohmann::json j = obs.toJson();
  j.update(extra, /*merge_objects=*/true);
  j["stage_times_s"]["output"] = secondsSince(t0);
  writeFileAtomically(dir / "summary.json", j.dump(2) + "\n");
  return j;
}

}  // namespace lnss::pipeline
