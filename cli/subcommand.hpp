// One `lnss` subcommand in its own file: it registers its options and runs when chosen.
// Commands (commands.cpp) owns the list; a new subcommand adds its factory below.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "lnss/time/epoch.hpp"

namespace lnss::scene {
struct SceneSettings;
}

namespace lnss::cli {

//! The wall-clock time as an Epoch (for CREATION_DATE), to the second (commands.cpp).
Epoch nowUtc();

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
//! `lnss proper-time` (proper_time_command.cpp): tau - TT and tau - LTC of the LNSS clocks.
std::unique_ptr<Subcommand> makeProperTimeCommand();
//! `lnss navigate` (navigate_command.cpp): orbit determination of an LNSS satellite from Earth-GNSS.
std::unique_ptr<Subcommand> makeNavigateCommand();
//! `lnss coverage` (coverage_command.cpp): lunar-surface users, DOP and position error.
std::unique_ptr<Subcommand> makeCoverageCommand();
//! `lnss export` (export_command.cpp): the scene as CZML and the offline 3D viewer.
std::unique_ptr<Subcommand> makeExportCommand();
}  // namespace lnss::cli
