// One `lnss` subcommand in its own file: it registers its options and runs when chosen.
// Commands (commands.cpp) owns the list; a new subcommand adds its factory below.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lnss::pipeline {
class Environment;
struct BodyShapes;
}
namespace lnss::orbit {
class Trajectory;
}
namespace lnss::scene {
struct SceneSettings;
}

namespace lnss::cli {

class Subcommand {
 public:
  virtual ~Subcommand() = default;
  //! Adds the subcommand and its options to `app`; returns it.
  virtual CLI::App* add(CLI::App& app) = 0;
  //! Runs it (after parsing). Errors are thrown as lnss error types; main maps exit codes.
  virtual int run() = 0;
};

/*! The LNSS satellite a command runs on: `satellite` as the user typed it (any case; "LNSS" for
 *  the only one; scene::SceneSettings::resolveLnss), or, when empty, the scene's only LNSS
 *  satellite. UsageError naming the choices when the scene has several and none is given. */
std::string chooseLnss(const scene::SceneSettings& scene, const std::string& satellite, const std::string& scene_file);

std::unique_ptr<Subcommand> makeVisibilityCommand();
std::unique_ptr<Subcommand> makeStudyCommand();

//! `lnss filter` (filter.cpp): the timing Kalman filter over a measurement schedule.
std::unique_ptr<Subcommand> makeFilterCommand();
//! `lnss render` (render_command.cpp): PNG snapshots, orbit plots, time-lapses.
std::unique_ptr<Subcommand> makeRenderCommand();
//! The study's pictures (render_command.cpp) at the scene's start into `dir`: orbits.png,
//! nrho_rotating.png (if the scene has an NRHO), gps_shell.png and snapshot_<ORBIT>.png for each
//! of `orbits` (empty: every LNSS of the scene). Returns the files written; a picture that fails
//! is reported on stderr and left out.
//! `env` / `bodies` / `tracks` (optional): the study's own Environment, meshes and 61-day
//! trajectories, used instead of building and propagating them again when they cover what a
//! picture needs.
std::vector<std::filesystem::path> writeStudyRenders(const scene::SceneSettings& s, const std::vector<std::string>& orbits,
                                                     const std::filesystem::path& dir, int width, int height,
                                                     const pipeline::Environment* env = nullptr,
                                                     const pipeline::BodyShapes* bodies = nullptr,
                                                     const std::map<std::string, orbit::Trajectory>* tracks = nullptr);

}  // namespace lnss::cli
