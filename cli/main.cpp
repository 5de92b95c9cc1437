// lnss — the command-line front end. A thin layer: parse, validate, call the library, print,
// and map error types to exit codes (0 ok, 1 internal/numerical failure, 2 usage or input).
#include <CLI/CLI.hpp>

#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lnss/core/error.hpp"

int main(int argc, char** argv) {
  // The study frees and reallocates megabyte buffers per filter run and per stage (truth and
  // series vectors, batches); glibc's default gives them back to the kernel (munmap, heap trim)
  // and every run faults them in again. A fixed 32 MiB mmap threshold (glibc's own dynamic
  // ceiling on 64-bit) and a 256 MiB trim threshold keep them: default study 6.68-6.80 s ->
  // 6.49-6.60 s wall, 177 k -> 144-152 k minor faults, peak 427-477 -> 462-484 MB (3 runs;
  // docs/performance.md).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  CLI::App app{"lnss — lunar navigation satellite time transfer from Earth-GPS.\n"
               "Every subcommand documents its options with --help."};
  app.set_version_flag("--version", std::string("lnss ") + LNSS_VERSION);
  app.require_subcommand(1);
  lnss::cli::Commands commands;
  commands.registerAll(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // An unknown first word is a mistyped subcommand: name it and list the commands (CLI11
    // would only say that a subcommand is required).
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known |= argc > 1 && sub->check_name(argv[1]);
    }
    if (argc > 1 && argv[1][0] != '-' && !known) {
      std::cerr << "lnss: usage error: unknown subcommand '" << argv[1] << "'; the commands are " << names
                << " (lnss SUBCOMMAND --help)\n";
      return 2;
    }
    app.exit(e);
    return 2;  // usage errors are exit code 2, whatever CLI11's own code
  }
  try {
    return commands.run();
  } catch (const lnss::InputError& e) {
    std::cerr << "lnss: input error: " << e.what() << "\n";
    return 2;
  } catch (const lnss::UsageError& e) {
    std::cerr << "lnss: usage error: " << e.what() << "\n";
    return 2;
  } catch (const lnss::CoverageError& e) {
    std::cerr << "lnss: coverage error: " << e.what() << "\n";
    return 2;
  } catch (const lnss::Error& e) {
    std::cerr << "lnss: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "lnss: internal error: " << e.what() << "\n";
    return 1;
  }
}
