// `lnss visibility` on the built binary: the contract's three files on a short ELFO run, and
// bad input (zero-length span, no satellites, pattern gaps, unknown block, negative
// beamwidth) refused with a message naming the field and exit code 2, nothing written.
#include <gtest/gtest.h>

#include "run_cli.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using lnss_test::Result;
using lnss_test::run;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const fs::path kScenes = fs::path(LNSS_SOURCE_DIR) / "scenes";

// The ELFO scene with one text replacement, written to a temporary folder.
fs::path variant(const std::string& tag, const std::string& from, const std::string& to) {
  std::string text = slurp(kScenes / "elfo.toml");
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (to == "<cut>") text.resize(at);  // drop everything from `from` on
    else text.replace(at, from.size(), to);
  }
  const fs::path dir = fs::temp_directory_path() / ("lnss_vis_cli_" + tag);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml") << text;
  return dir;
}

}  // namespace

TEST(VisibilityCli, WritesTheContractFilesForAShortRun) {
  const fs::path out = fs::temp_directory_path() / "lnss_vis_cli_ok";
  fs::remove_all(out);
  const Result r = run("visibility --scene " + (kScenes / "elfo.toml").string() + " --out " + out.string() +
                       " --duration-days 0.25 --sensitivity-db -2 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* k : {"visible_ge1_percent", "visible_ge4_percent", "max_ecop_s", "step_s", "duration_s", "gps_satellites"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["gps_satellites"], 31);
  EXPECT_EQ(j["duration_s"], 21600.0);
  EXPECT_EQ(j["schedule_format"], "lnss-schedule/3");
  EXPECT_FALSE(j.contains("by_system"));  // GPS only
  EXPECT_TRUE(j.contains("sensitivity_by_power_offset_db"));
  EXPECT_TRUE(j["provenance"].contains("files"));
  std::ifstream sched(out / "schedule.csv");
  std::string header;
  std::getline(sched, header);
  for (const char* c : {"utc", "prn", "block", "visible", "cn0_dbhz", "range_m", "range_rate_mps", "off_boresight_deg", "system"})
    EXPECT_NE(header.find(c), std::string::npos) << c;
  std::ifstream iv(out / "intervals.csv");
  std::getline(iv, header);
  EXPECT_EQ(header, "prn,block,start_utc,stop_utc,start_t_s,stop_t_s,duration_s,system");
  std::string first;
  ASSERT_TRUE(static_cast<bool>(std::getline(iv, first)));
  EXPECT_NE(first.find('.'), std::string::npos);  // sub-second edges
}

TEST(VisibilityCli, BadInputIsRefusedWithExitCode2) {
  struct Case {
    std::string tag, from, to, needle;
  };
  std::ofstream(fs::temp_directory_path() / "lnss_gap_pattern.csv") << "theta_deg,gain_dbi\n0,14\n2,\n4,13\n";
  const std::string blocks = slurp(kScenes / "antennas" / "gps_l1_blocks.toml");
  std::string bad_blocks = blocks;
  bad_blocks.replace(bad_blocks.find("name = \"IIF\""), 12, "name = \"IIX\"");
  std::ofstream(fs::temp_directory_path() / "lnss_bad_blocks.toml") << bad_blocks;
  const std::vector<Case> cases = {
      {"zero_span", "duration_days = 61.0", "duration_days = 0.0", "duration"},
      {"no_lnss", "[[lnss]]", "<cut>", "[[lnss]]"},
      {"gap", "beamwidth_3db_deg = 12.2", "beamwidth_3db_deg = 12.2\npattern_file = \"" +
                                              (fs::temp_directory_path() / "lnss_gap_pattern.csv").string() + "\"",
       "gap in the pattern"},
      {"block", "model = \"antennas/gps_l1_blocks.toml\"",
       "model = \"" + (fs::temp_directory_path() / "lnss_bad_blocks.toml").string() + "\"", "unknown block"},
      {"beamwidth", "beamwidth_3db_deg = 12.2", "beamwidth_3db_deg = -12.2", "beamwidth_3db_deg"},
  };
  for (const Case& c : cases) {
    const fs::path dir = variant(c.tag, c.from, c.to);
    const fs::path out = dir / "out";
    const Result r = run("visibility --scene " + (dir / "scene.toml").string() + " --data-dir " + kScenes.string() +
                         " --out " + out.string());
    EXPECT_EQ(r.code, 2) << c.tag << ": " << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.tag << ": " << r.out;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << c.tag;
  }
}

// Oracle: the same run with the schedule. --no-schedule writes no schedule.csv and the same
// summary metrics, intervals.csv and timeline.csv byte for byte (the counts come from the
// access intervals either way); and a 1 s grid refines its edges to the same 1 ms.
TEST(VisibilityCli, NoScheduleWritesTheSameMetricsWithoutTheSchedule) {
  const fs::path with = fs::temp_directory_path() / "lnss_vis_cli_with_schedule";
  const fs::path without = fs::temp_directory_path() / "lnss_vis_cli_no_schedule";
  fs::remove_all(with);
  fs::remove_all(without);
  const std::string args = "visibility --scene " + (kScenes / "elfo.toml").string() + " --duration-days 0.25 --out ";
  ASSERT_EQ(run(args + with.string()).code, 0);
  const Result r = run(args + without.string() + " --no-schedule");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(with / "schedule.csv"));
  EXPECT_FALSE(fs::exists(without / "schedule.csv"));
  EXPECT_EQ(slurp(with / "intervals.csv"), slurp(without / "intervals.csv"));
  EXPECT_EQ(slurp(with / "timeline.csv"), slurp(without / "timeline.csv"));
  auto a = nlohmann::json::parse(slurp(with / "summary.json"));
  auto b = nlohmann::json::parse(slurp(without / "summary.json"));
  for (auto* j : {&a, &b}) {
    j->erase("stage_times_s");
    j->erase("provenance");
  }
  EXPECT_EQ(a, b);
  const fs::path fine = fs::temp_directory_path() / "lnss_vis_cli_1s";
  fs::remove_all(fine);
  ASSERT_EQ(run(args + fine.string() + " --no-schedule --step-s 1").code, 0);
  const auto f = nlohmann::json::parse(slurp(fine / "summary.json"));
  EXPECT_EQ(f["step_s"], 1.0);
  EXPECT_EQ(f["epochs"], 21601);
  // The exact (event) metrics depend on the grid only through the windows it misses (none in
  // these 6 h: the same access intervals), so the 1 s and 60 s runs agree to the edges' 1 ms:
  // an ECOP by <= 2 ms, the coverage by <= 2 edges x 1 ms per interval over the 21 600 s.
  ASSERT_EQ(f["exact"]["access_intervals"], a["exact"]["access_intervals"]);
  const double span_ms = 21600e3, n_iv = a["exact"]["access_intervals"].get<double>();
  EXPECT_NEAR(f["exact"]["max_ecop_s"].get<double>(), a["exact"]["max_ecop_s"].get<double>(), 2e-3);
  EXPECT_NEAR(f["exact"]["visible_ge1_percent"].get<double>(), a["exact"]["visible_ge1_percent"].get<double>(),
              100.0 * 2.0 * n_iv / span_ms);
  fs::remove_all(with);
  fs::remove_all(without);
  fs::remove_all(fine);
}
