#include "commands.hpp"
#include "subcommand.hpp"

#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/pipeline/products.hpp"
#include "lnss/core/error.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/scene/scene.hpp"

namespace lnss::cli {
namespace fs = std::filesystem;

// The subcommands that live in their own files (see subcommand.hpp).
std::string chooseLnss(const scene::SceneSettings& s, const std::string& satellite, const std::string& scene_file) {
  if (!satellite.empty()) return s.resolveLnss(satellite, "--satellite").name;
  if (s.lnss.empty()) throw InputError(scene_file, 0, "lnss", "at least one [[lnss]] satellite", "the scene has none");
  if (s.lnss.size() == 1) return s.lnss.front().name;
  std::string names;
  for (const auto& o : s.lnss) names += (names.empty() ? "" : ", ") + o.name;
  throw UsageError(scene_file + " has " + std::to_string(s.lnss.size()) + " LNSS satellites (" + names +
                   "): choose one with --satellite");
}

std::vector<std::unique_ptr<Subcommand> (*)()> subcommandFactories() {
  return {&makeVisibilityCommand, &makeFilterCommand, &makeStudyCommand, &makeRenderCommand, &makeProperTimeCommand,
          &makeNavigateCommand, &makeCoverageCommand, &makeExportCommand};
}
using nlohmann::json;

namespace {

Body parseBody(const std::string& s, const char* option) {
  if (s == "sun") return Body::Sun;
  if (s == "moon") return Body::Moon;
  if (s == "earth") return Body::Earth;
  throw UsageError(std::string(option) + ": expected sun, moon or earth, got '" + s + "'");
}

std::vector<fs::path> toPaths(const std::vector<std::string>& v) {
  return {v.begin(), v.end()};
}


json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

// The wall-clock time as an Epoch (for CREATION_DATE), to the second.
Epoch nowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  return Epoch::fromCalendar({tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min,
                              static_cast<double>(std::min(tm.tm_sec, 59))},
                             TimeScale::UTC);
}

void Commands::registerAll(CLI::App& app) {
  ephemeris_ = app.add_subcommand(
      "ephemeris",
      "Print the state (position_m, velocity_mps; ICRF axes unless --frame) of the Sun, Moon or "
      "Earth, or of a scene's LNSS or GPS satellite, as JSON.");
  ephemeris_->add_option("--body", eph_.body, "sun, moon or earth")->check(CLI::IsMember({"sun", "moon", "earth"}));
  ephemeris_->add_option("--satellite", eph_.satellite, "a scene satellite: an LNSS name, G01..G32, or E01..E36 with systems = [\"GPS\", \"Galileo\"] (needs --scene)");
  ephemeris_->add_option("--center", eph_.center, "earth or moon (default earth)")->check(CLI::IsMember({"earth", "moon"}));
  ephemeris_->add_option("--utc", eph_.utc, "epoch, ISO 8601 (UTC unless a scale suffix such as ' TDB' is given)")->required();
  ephemeris_->add_option("--scene", eph_.scene, "scene file (TOML); its ephemeris settings apply");
  ephemeris_->add_option("--frame", eph_.frame, "output axes: ICRF (default), ITRF, TEME, MoonME, MoonPA, EarthMoonRotating");
  ephemeris_->add_option("--ephemeris", eph_.backend, "ephemeris backend without a scene: swisseph (default, DE431 files of swe-basic-data) or erfa")
      ->check(CLI::IsMember({"erfa", "swisseph"}));
  ephemeris_->add_option("--data-dir", eph_.data_dirs, "extra folders to resolve the scene's relative paths");
  ephemeris_->get_option("--ephemeris")->excludes(ephemeris_->get_option("--scene"));

  states_ = app.add_subcommand(
      "states",
      "Tabulate the states of the Sun, Moon, every GPS satellite and every LNSS satellite of a "
      "scene over its span: DIR/bodies.csv, gps.csv, lnss.csv and summary.json.");
  states_->add_option("--scene", states_opt_.scene, "scene file (default scenes/paper.toml)");
  states_->add_option("--out", states_opt_.out, "output folder (created)")->required();
  states_->add_option("--step-s", states_opt_.step_s, "sampling step [s] (default: the scene's step)")->check(CLI::PositiveNumber);
  states_->add_option("--duration-days", states_opt_.duration_days, "span [days] (default: the scene's)")->check(CLI::PositiveNumber);
  states_->add_option("--data-dir", states_opt_.data_dirs, "extra folders to resolve the scene's relative paths");

  orbit_ = app.add_subcommand(
      "orbit",
      "Propagate the scene's LNSS satellite(s) over the scenario span and write a CCSDS OEM 2.0 "
      "(KVN) file, one segment per satellite (Moon-centred, ICRF axes, km and km/s); print a JSON "
      "summary (model, radius and altitude range) to stdout.");
  orbit_->add_option("--scene", orbit_opt_.scene, "scene file (TOML)")->required();
  orbit_->add_option("--out", orbit_opt_.out, "output OEM file (written atomically)")->required();
  orbit_->add_option("--satellite", orbit_opt_.satellite, "one LNSS satellite of the scene (default: all)");
  orbit_->add_option("--step-s", orbit_opt_.step_s, "sampling step [s] (default: the scene's propagation.output_step_s)")
      ->check(CLI::PositiveNumber);
  orbit_->add_option("--duration-days", orbit_opt_.duration_days, "span [days] (default: the scene's)")
      ->check(CLI::PositiveNumber);
  orbit_->add_option("--time-system", orbit_opt_.time_system, "OEM TIME_SYSTEM: UTC (default), TDB, TT, TAI or GPS")
      ->check(CLI::IsMember({"UTC", "TDB", "TT", "TAI", "GPS"}));
  orbit_->add_option("--oem-version", orbit_opt_.oem_version, "CCSDS_OEM_VERS: 2 (default, 502.0-B-2) or 3 (502.0-B-3)")
      ->check(CLI::IsMember({"2", "3"}));
  orbit_->add_option("--oem-format", orbit_opt_.oem_format, "kvn (default, key = value text) or xml (CCSDS 505.0-B NDM/XML)")
      ->check(CLI::IsMember({"kvn", "xml"}));
  orbit_->add_option("--data-dir", orbit_opt_.data_dirs, "extra folders to resolve the scene's relative paths");

  check_ = app.add_subcommand("check", "Validate a scene file and print what it loads, as JSON.");
  check_->add_option("scene", check_opt_.scene, "scene file (TOML)")->required();
  check_->add_option("--data-dir", check_opt_.data_dirs, "extra folders to resolve relative paths");

  for (auto& make : subcommandFactories()) {
    extra_.push_back(make());
    extra_apps_.push_back(extra_.back()->add(app));
  }
}

int Commands::run() {
  if (ephemeris_->parsed()) return runEphemeris();
  if (states_->parsed()) return runStates();
  if (check_->parsed()) return runCheck();
  if (orbit_->parsed()) return runOrbit();
  for (std::size_t i = 0; i < extra_.size(); ++i)
    if (extra_apps_[i]->parsed()) return extra_[i]->run();
  throw UsageError("no subcommand given (see lnss --help)");
}

int Commands::runEphemeris() {
  const Epoch t = [&] {
    try {
      return Epoch::parse(eph_.utc, TimeScale::UTC);
    } catch (const InputError& e) {
      throw InputError("--utc", 0, e.field(), e.expected(), "got '" + eph_.utc + "'");
    }
  }();
  const Body center = parseBody(eph_.center, "--center");
  const FrameId frame = pipeline::outputFrameAbout(eph_.frame, center, "--frame");
  if (eph_.body.empty() == eph_.satellite.empty())
    throw UsageError("give exactly one of --body or --satellite");
  if (!eph_.satellite.empty() && eph_.scene.empty())
    throw UsageError("--satellite needs --scene (the satellite is defined there)");

  json out;
  out["utc"] = t.toIso8601(TimeScale::UTC, 6);
  out["tdb"] = t.toIso8601(TimeScale::TDB, 6);
  out["center"] = eph_.center;
  out["frame"] = eph_.frame == "ICRF" ? std::string("ICRF") : std::string(toString(frame));
  PosVel pv;
  if (!eph_.scene.empty()) {
    const scene::SceneSettings s = scene::loadScene(eph_.scene, toPaths(eph_.data_dirs));
    const pipeline::Environment env(s);
    if (!eph_.satellite.empty()) {
      out["satellite"] = eph_.satellite;
      const StateVector sv = pipeline::computeState(env, eph_.satellite, t, frame);
      pv = sv.pv;
    } else {
      out["body"] = eph_.body;
      const Body target = parseBody(eph_.body, "--body");
      pv = pipeline::bodyStateIn(env.ephemeris(), env.frames(), target, center, t, frame);
    }
    out["provenance"] = env.provenance();
  } else {
    // Without a scene: SwissEph (the default) unless --ephemeris erfa.
    const auto r = pipeline::bodyStateWithoutScene(
        eph_.backend == "erfa" ? EphemerisSettings::Backend::Erfa : EphemerisSettings::Backend::SwissEph,
        parseBody(eph_.body, "--body"), center, t, frame);
    pv = r.pv;
    out["body"] = eph_.body;
    out["provenance"] = {{"ephemeris", r.ephemeris}};
  }
  out["position_m"] = vec(pv.position_m);
  out["velocity_mps"] = vec(pv.velocity_mps);
  std::cout << out.dump(2) << "\n";
  return 0;
}

int Commands::runStates() {
  scene::SceneSettings s = scene::loadScene(states_opt_.scene, toPaths(states_opt_.data_dirs));
  if (states_opt_.step_s > 0) s.scenario.step = Duration::seconds(states_opt_.step_s);
  if (states_opt_.duration_days > 0) s.scenario.duration = Duration::days(states_opt_.duration_days);
  const pipeline::Environment env(s);
  const json summary = pipeline::writeStates(env, pipeline::RunSpan::of(s), states_opt_.out);
  std::cerr << "lnss states: " << summary["epochs"] << " epochs x " << env.gps().size() << " GPS + " << s.lnss.size()
            << " LNSS satellites -> " << states_opt_.out << "\n";
  return 0;
}

int Commands::runOrbit() {
  scene::SceneSettings s = scene::loadScene(orbit_opt_.scene, toPaths(orbit_opt_.data_dirs));
  if (orbit_opt_.duration_days > 0) s.scenario.duration = Duration::days(orbit_opt_.duration_days);
  const Duration step = orbit_opt_.step_s > 0 ? Duration::seconds(orbit_opt_.step_s) : s.propagation.output_step;
  std::vector<std::string> names;
  if (!orbit_opt_.satellite.empty()) names.push_back(s.resolveLnss(orbit_opt_.satellite).name);
  else for (const auto& o : s.lnss) names.push_back(o.name);
  if (names.empty()) throw InputError(s.file.string(), 0, "lnss", "at least one [[lnss]] satellite");
  const pipeline::Environment env(s);
  const json summary = pipeline::writeOrbits(env, names, pipeline::RunSpan::of(s), step,
                                             timeScaleFromString(orbit_opt_.time_system), orbit_opt_.out, nowUtc(),
                                             {orbit_opt_.oem_version + ".0", orbit_opt_.oem_format == "xml" ? orbit::OemFormat::Xml : orbit::OemFormat::Kvn});
  std::cout << summary.dump(2) << "\n";
  return 0;
}

int Commands::runCheck() {
  const scene::SceneSettings s = scene::loadScene(check_opt_.scene, toPaths(check_opt_.data_dirs));
  const pipeline::Environment env(s);
  // A check builds and CGAL-checks the body meshes too (a bad DEM or mesh fails here).
  const json out = pipeline::checkSummary(env, pipeline::buildBodyShapes(s));
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace lnss::cli
