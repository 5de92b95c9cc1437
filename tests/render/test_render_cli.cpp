// `lnss render` on the built binary: a small snapshot written atomically, and bad input (epoch
// outside the scene span, unparsable epoch, zero or huge size, missing texture) as exit code 2
// with a message naming the option or file.
#include <gtest/gtest.h>

#include <filesystem>

#include "run_cli.hpp"

namespace {
using lnss::test::runCli;
auto run(const std::string& args) { return runCli(args); }
namespace fs = std::filesystem;
const std::string kScene = std::string(LNSS_SOURCE_DIR) + "/scenes/llo.toml";
}  // namespace

TEST(RenderCli, SmallSnapshotIsWrittenWithNoTemporaryLeft) {
  const fs::path dir = fs::temp_directory_path() / "lnss_render_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "snap.png";
  const auto r = run("render --scene " + kScene + " --utc 2025-11-09T00:50:00 --width 160 --height 120 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(fs::file_size(out), 1000u);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  EXPECT_NE(r.out.find("\"msaa_samples\""), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(RenderCli, BadInputIsExitCode2NamingIt) {
  const std::string out = (fs::temp_directory_path() / "lnss_render_bad.png").string();
  struct Case {
    std::string args, needle;
  };
  for (const Case& c : {Case{"--utc 2030-01-01T00:00:00", "--utc"},
                        Case{"--utc 2025-11-08T23:00:00", "scene span"},
                        Case{"--utc 2025-11-09T00:00:00 --span-s 1e8", "--span-s"},
                        Case{"--utc yesterday", "--utc"},
                        Case{"--utc 2025-11-09T00:00:00 --width 0", "--width"},
                        Case{"--utc 2025-11-09T00:00:00 --height 99999", "--height"},
                        Case{"--utc 2025-11-09T00:00:00 --earth-texture /nonexistent/e.jpg", "/nonexistent/e.jpg"},
                        Case{"--utc 2025-11-09T00:00:00 --view orbits --moon-texture /nonexistent/m.jpg", "--moon-texture"},
                        Case{"--utc 2025-11-09T00:00:00 --satellite XYZ", "XYZ"},
                        Case{"--utc 2025-11-09T00:00:00 --view nrho-rotating", "NRHO"}}) {
    SCOPED_TRACE(c.args);
    const auto r = run("render --scene " + kScene + " --out " + out + " " + c.args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(RenderCli, HelpDocumentsTheOptions) {
  const auto r = run("render --help");
  EXPECT_EQ(r.code, 0);
  for (const char* opt : {"--scene", "--utc", "--out", "--width", "--height", "--view", "--satellite", "--span-s",
                          "--frame-step-s", "--earth-texture", "--moon-texture"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}
