// The subcommands of `lnss`. Each registers its options on the CLI11 app and, when chosen,
// runs against a pipeline::Environment built from the scene (or the defaults without one).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "subcommand.hpp"

namespace lnss::cli {

struct EphemerisOptions {
  std::string body, center = "earth", utc, scene, satellite, frame = "ICRF", backend;
  std::vector<std::string> data_dirs;
};

struct StatesOptions {
  std::string scene = "scenes/paper.toml", out, frame = "GCRF";
  double step_s = 0.0;
  double duration_days = 0.0;
  std::vector<std::string> data_dirs;
};

struct OrbitOptions {
  std::string scene, out, satellite, time_system = "UTC";
  double step_s = 0.0;
  double duration_days = 0.0;
  std::vector<std::string> data_dirs;
  std::string oem_version = "2";
  std::string oem_format = "kvn";
};

struct CheckOptions {
  std::string scene;
  std::vector<std::string> data_dirs;
};

class Commands {
 public:
  void registerAll(CLI::App& app);
  int run();

 private:
  int runEphemeris();
  int runStates();
  int runCheck();
  int runOrbit();
  CLI::App* ephemeris_ = nullptr;
  CLI::App* states_ = nullptr;
  CLI::App* check_ = nullptr;
  CLI::App* orbit_ = nullptr;
  EphemerisOptions eph_;
  StatesOptions states_opt_;
  CheckOptions check_opt_;
  OrbitOptions orbit_opt_;
  std::vector<std::unique_ptr<Subcommand>> extra_;
  std::vector<CLI::App*> extra_apps_;
};

}  // namespace lnss::cli
