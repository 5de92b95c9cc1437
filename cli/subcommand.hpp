// One `lnss` subcommand in its own file: it registers its options and runs when chosen.
// Commands (commands.cpp) owns the list; a new subcommand adds its factory below.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <string>

namespace lnss::cli {

class Subcommand {
 public:
  virtual ~Subcommand() = default;
  //! Adds the subcommand and its options to `app`; returns it.
  virtual CLI::App* add(CLI::App& app) = 0;
  //! Runs it (after parsing). Errors are thrown as lnss error types; main maps exit codes.
  virtual int run() = 0;
};

std::unique_ptr<Subcommand> makeVisibilityCommand();
std::unique_ptr<Subcommand> makeStudyCommand();

//! Writes `text` to `path` through a temporary file in the same folder and a rename, so a
//! reader never sees a half-written file.
void writeAtomically(const std::filesystem::path& path, const std::string& text);

//! `lnss filter` (filter.cpp): the timing Kalman filter over a measurement schedule.
std::unique_ptr<Subcommand> makeFilterCommand();

}  // namespace lnss::cli
