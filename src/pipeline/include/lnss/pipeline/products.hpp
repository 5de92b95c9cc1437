// lnss/pipeline/products.hpp — the state tables and trajectories of a scene, as files for other
// tools: `lnss states` (CSV) and `lnss orbit` (CCSDS OEM).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/orbit/oem.hpp"
#include "lnss/pipeline/observe.hpp"

namespace lnss::pipeline {

/*! DIR/bodies.csv (geocentric Sun and Moon, GCRF), DIR/gps.csv (every GPS satellite, GCRF),
 *  DIR/lnss.csv (every LNSS satellite, MoonInertial) on the span's grid, and DIR/summary.json,
 *  each through a temporary name and a rename. Creates DIR; returns the summary. */
nlohmann::json writeStates(const Environment& env, const RunSpan& span, const std::filesystem::path& dir);

//! What `lnss check` prints of a loaded scene: scenario, satellite counts and names, and the
//! provenance of the environment and of the body meshes (built and CGAL-checked by the caller).
nlohmann::json checkSummary(const Environment& env, const BodyShapes& bodies);

//! The form of a written OEM: CCSDS_OEM_VERS and KVN or XML.
struct OemOutput {
  std::string version = "2.0";                    //!< "2.0" (502.0-B-2) or "3.0" (502.0-B-3)
  orbit::OemFormat format = orbit::OemFormat::Kvn;
};

/*! One CCSDS OEM file (`output`: version 2.0 or 3.0, KVN or XML) with a segment per satellite
 *  of `names` (MoonInertial, km and km/s, `step`, TIME_SYSTEM `time_system`), written
 *  atomically; returns the summary (per satellite the model, samples, radius and altitude range). */
nlohmann::json writeOrbits(const Environment& env, const std::vector<std::string>& names, const RunSpan& span,
                           const Duration& step, TimeScale time_system, const std::filesystem::path& oem,
                           const Epoch& creation, const OemOutput& output = {});

}  // namespace lnss::pipeline
