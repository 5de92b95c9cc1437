// `lnss render` on the built binary: a small snapshot written atomically that counts the lines
// of sight as `lnss visibility` does, a time-lapse, and bad input (epoch outside the scene span,
// unparsable epoch, zero or huge size, missing texture) as exit code 2 naming the option or file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_cli.hpp"

namespace {
using lnss_test::run;
namespace fs = std::filesystem;
const std::string kScene = std::string(LNSS_SOURCE_DIR) + "/scenes/llo.toml";
}  // namespace

TEST(RenderCli, SnapshotIsWrittenAtomicallyAndAgreesWithLnssVisibility) {
  // Oracle: `lnss visibility` on the same scene; its schedule lists the unblocked lines of each
  // epoch with their C/N0. The snapshot at 00:10 must count the same clear lines, and the same
  // number above the tracking threshold (15 dB-Hz, the scene's receiver).
  const fs::path dir = fs::temp_directory_path() / "lnss_render_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string elfo = std::string(LNSS_SOURCE_DIR) + "/scenes/elfo.toml";
  const fs::path out = dir / "snap.png";
  const auto r = run("render --scene " + elfo + " --utc 2025-11-09T00:10:00 --width 160 --height 120 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(fs::file_size(out), 1000u);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  const auto v = run("visibility --scene " + elfo + " --duration-days 0.01 --out " + (dir / "vis").string());
  ASSERT_EQ(v.code, 0) << v.out;
  std::ifstream csv(dir / "vis" / "schedule.csv");
  std::string line;
  std::getline(csv, line);  // header: utc,t_s,prn,block,visible,cn0_dbhz,...
  int clear = 0, above = 0;
  while (std::getline(csv, line)) {
    if (line.rfind("2025-11-09T00:10:00.000Z,", 0) != 0) continue;
    std::stringstream ss(line);
    std::string field;
    for (int i = 0; i < 6; ++i) std::getline(ss, field, ',');
    ++clear;
    above += std::stod(field) > 15.0;
  }
  ASSERT_GT(clear, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  const auto& l = j.at("lines_of_sight");
  EXPECT_EQ(l.at("clear_above_threshold").get<int>() + l.at("clear_below_threshold").get<int>(), clear) << r.out;
  EXPECT_EQ(l.at("clear_above_threshold").get<int>(), above) << r.out;
  EXPECT_EQ(j.at("msaa_samples").get<int>(), 4);
  fs::remove_all(dir);
}

TEST(RenderCli, TimeLapseWritesNumberedFrames) {
  const fs::path dir = fs::temp_directory_path() / "lnss_render_lapse";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto r = run("render --scene " + kScene + " --utc 2025-11-09T00:00:00 --view orbits --span-s 1200 --frame-step-s 600 "
                     "--width 160 --height 120 --out " + (dir / "lapse.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"lapse_0000.png", "lapse_0001.png", "lapse_0002.png"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "lapse_0003.png"));
  EXPECT_FALSE(fs::exists(dir / "lapse.png"));
  // The MP4 exists exactly when ffmpeg is on PATH (it is never installed by the project).
  const bool ffmpeg = std::system("command -v ffmpeg > /dev/null 2>&1") == 0;
  EXPECT_EQ(fs::exists(dir / "lapse.mp4"), ffmpeg) << r.out;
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
