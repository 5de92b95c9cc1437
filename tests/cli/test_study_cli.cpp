// `lnss study` on short spans: the files a reader expects, results.json identical between a
// serial run and a 2-rank MPI run, resume after an interruption giving the same results.json
// without redoing finished cases, a failing case reported while the others finish, and the
// report opening in headless Chromium.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_cli.hpp"

namespace fs = std::filesystem;
using lnss_test::run;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kPaper = std::string(LNSS_SOURCE_DIR) + "/scenes/paper.toml";
// Two orbits, two clocks, two rates, half a day: 8 cases in a few seconds.
const std::string kSmall = "--scene " + kPaper + " --orbits ELFO LLO --clocks CSAC DSAC --m 1 5 --duration-days 0.5 --quiet";

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lnss_study_" + name);
  fs::remove_all(d);
  return d;
}

// The ELFO with the CSAC, no reconciliation, and `args`: the short studies of the edge-case
// tests. Expects exit 0; returns the output folder.
fs::path elfoCsacStudy(const std::string& name, const std::string& args) {
  const fs::path out = fresh(name);
  const auto r = run("study --scene " + kPaper + " --orbits ELFO --clocks CSAC --no-reconcile --quiet " + args + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  return out;
}

}  // namespace

TEST(StudyCli, WritesResultsTablesPlotsAndReport) {
  const fs::path out = fresh("full");
  const auto r = run("study " + kSmall + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(slurp(out / "results.json"));
  ASSERT_EQ(j["cases"].size(), 8u);
  for (const auto& c : j["cases"])
    for (const char* k : {"orbit", "clock", "m", "seed", "rms_bias_us", "rms_drift_ns_per_s", "lunar_uere_m",
                          "visible_ge1_percent", "visible_ge4_percent", "max_ecop_s"})
      EXPECT_TRUE(c.contains(k)) << k;
  EXPECT_TRUE(j.contains("scene_sha256"));
  EXPECT_EQ(j["lnss_version"].get<std::string>().empty(), false);
  const std::string tables = slurp(out / "tables.md");
  EXPECT_NE(tables.find("Table 3"), std::string::npos);
  // The paper's CSAC/ELFO bias beside ours: the number after "0.0405 / " is this run's
  // rms_bias_us of ELFO + CSAC at m = 5.
  const std::size_t at = tables.find("0.0405 / ");
  ASSERT_NE(at, std::string::npos);
  double ours_us = -1.0;
  for (const auto& c : j["cases"])
    if (c["orbit"] == "ELFO" && c["clock"] == "CSAC" && c["m"] == 5) ours_us = c["rms_bias_us"].get<double>();
  ASSERT_GT(ours_us, 0.0);
  EXPECT_NEAR(std::stod(tables.substr(at + 9, 12)), ours_us, 1e-4);  // printed to 4 decimals
  for (const char* f : {"plots/visibility_ELFO.png", "plots/visibility_zoom_LLO.png", "plots/filter_LLO_CSAC.png",
                        "plots/uere_m5.png", "plots/uere_vs_m.png", "report.html", "renders/orbits.png",
                        "renders/nrho_rotating.png", "renders/gps_shell.png", "renders/snapshot_ELFO.png",
                        "renders/snapshot_LLO.png"})
    EXPECT_GT(fs::file_size(out / f), 1000u) << f;
  EXPECT_FALSE(fs::exists(out / "renders" / "snapshot_PCO.png")) << "only the study's orbits get a snapshot";
  const std::string html = slurp(out / "report.html");
  EXPECT_EQ(html.find("http://"), std::string::npos);  // nothing to fetch
  EXPECT_EQ(html.find("https://"), std::string::npos);

  // Headless Chromium renders the page with its images (the figures make it far larger than a
  // blank or broken page, whose PNG compresses to a few kB).
  if (std::system("command -v chromium > /dev/null 2>&1") != 0) GTEST_SKIP() << "chromium not installed";
  const fs::path shot = out / "report_screenshot.png";
  const std::string cmd = "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1300,2400 "
                          "--screenshot=" + shot.string() + " file://" + (out / "report.html").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string png = slurp(shot);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_GT(png.size(), 60000u);
}

// A span shorter than twice the filter's 6 h convergence draws the drift panel over the whole
// span: a panel of no points had failed gnuplot (exit 1, "x range is invalid") and with it the
// study. Oracle: the figure exists and its data file's drift blocks start at t = 0.
TEST(StudyCli, AShortSpanStillDrawsTheFilterFigures) {
  const fs::path out = elfoCsacStudy("short", "--m 5 --duration-days 0.2");
  ASSERT_TRUE(fs::exists(out / "results.json"));
  EXPECT_TRUE(fs::exists(out / "plots" / "filter_ELFO_CSAC.png"));
  std::istringstream data(slurp(out / "plots" / "data" / "filter_ELFO_CSAC_m5.dat"));
  std::string line;
  int blank_run = 0, block = 0;
  double first_drift_t = -1.0;
  while (std::getline(data, line)) {
    if (line.empty() || line[0] == '#') {
      if (line.empty() && ++blank_run == 2) ++block;
      continue;
    }
    blank_run = 0;
    if (block == 2) {
      first_drift_t = std::stod(line);
      break;
    }
  }
  EXPECT_EQ(first_drift_t, 0.0);
}

// A study of 14 minutes: its proper-time tables (1 h nodes, 1 h margin) held fewer nodes than
// the 5-point stencil, and every case failed in its orbit stage. Oracle: no failures, one case
// per clock and m.
TEST(StudyCli, AStudyShorterThanAnHourRuns) {
  const fs::path out = elfoCsacStudy("minutes", "--m 1 --duration-days 0.01 --no-plots");
  ASSERT_TRUE(fs::exists(out / "results.json"));
  const auto j = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_EQ(j["cases"].size(), 1u);
  EXPECT_TRUE(j["failures"].empty()) << j["failures"].dump();
}

// Update rates past the paper's m = 60: the UERE-against-m figure's m axis had stopped at 80,
// so a study of m = 120 alone had no point in range and failed gnuplot ("all points y value
// undefined"). Oracle: exit 0 and the figure written.
TEST(StudyCli, AnUpdateRatePastEightyStillDrawsUereAgainstM) {
  const fs::path out = elfoCsacStudy("m120", "--m 120 --duration-days 0.3");
  EXPECT_TRUE(fs::exists(out / "plots" / "uere_vs_m.png"));
}

TEST(StudyCli, MpiTwoRanksMatchesTheSerialRun) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed";
  const fs::path serial = fresh("serial"), mpi = fresh("mpi");
  ASSERT_EQ(run("study " + kSmall + " --no-plots --out " + serial.string()).code, 0);
  const auto r = lnss_test::runCommand("mpirun --allow-run-as-root --oversubscribe -n 2 " + std::string(LNSS_CLI) +
                                       " study " + kSmall + " --no-plots --out " + mpi.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto log = nlohmann::json::parse(slurp(mpi / "study_log.json"));
  EXPECT_EQ(log["ranks"], 2);
  EXPECT_EQ(slurp(serial / "results.json"), slurp(mpi / "results.json"));
}

TEST(StudyCli, ResumeSkipsFinishedCasesAndGivesTheSameResults) {
  const fs::path out = fresh("resume");
  ASSERT_EQ(run("study " + kSmall + " --no-plots --out " + out.string()).code, 0);
  const std::string first = slurp(out / "results.json");
  // "Interrupt": lose the results and half of one orbit's cases; keep the others' timestamps.
  fs::remove(out / "results.json");
  fs::remove(out / "cases" / "LLO_CSAC_m1_s1.json");
  fs::remove(out / "cases" / "LLO_DSAC_m5_s1.json");
  const auto kept = fs::last_write_time(out / "cases" / "ELFO_CSAC_m1_s1.json");
  const auto r = run("study " + kSmall + " --no-plots --resume --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(out / "results.json"), first);
  EXPECT_EQ(fs::last_write_time(out / "cases" / "ELFO_CSAC_m1_s1.json"), kept);
  EXPECT_TRUE(fs::exists(out / "cases" / "LLO_CSAC_m1_s1.json"));
}

// scenes/elfo.toml plus SHORT, an OEM orbit that covers 1 hour of a 12-hour study: SHORT's
// orbit stage fails, ELFO's does not. Returns the scene file.
namespace {
fs::path sceneWithAShortOrbit(const std::string& name) {
  const fs::path dir = fresh(name);
  fs::create_directories(dir);
  EXPECT_EQ(run("orbit --scene " + std::string(LNSS_SOURCE_DIR) + "/scenes/llo.toml --duration-days 0.04 --out " +
                (dir / "short.oem").string()).code, 0);
  std::string scene = slurp(LNSS_SOURCE_DIR "/scenes/elfo.toml");
  scene += "\n[[lnss]]\nname = \"SHORT\"\norbit = \"oem\"\nfile = \"" + (dir / "short.oem").string() + "\"\n";
  std::ofstream(dir / "scene.toml") << scene;
  return dir / "scene.toml";
}
}  // namespace

TEST(StudyCli, AFailingOrbitIsReportedAndTheOthersFinish) {
  const fs::path out = fresh("fail");
  const auto r = run("study --scene " + sceneWithAShortOrbit("fail_scene").string() + " --data-dir " + LNSS_SOURCE_DIR +
                     "/scenes --clocks CSAC --m 5 --duration-days 0.5 --no-plots --no-reconcile --quiet --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;  // not every case succeeded
  const auto j = nlohmann::json::parse(slurp(out / "results.json"));
  ASSERT_EQ(j["cases"].size(), 1u);
  EXPECT_EQ(j["cases"][0]["orbit"], "ELFO");
  ASSERT_EQ(j["failures"].size(), 1u);
  EXPECT_EQ(j["failures"][0]["orbit"], "SHORT");
  EXPECT_EQ(j["failures"][0]["clock"], "CSAC");
  EXPECT_NE(j["failures"][0]["error"].get<std::string>().find("outside the span"), std::string::npos) << j["failures"][0]["error"];
}

// Every case failing, with figures on: the study reports its failures (exit 1, results.json,
// report.html) instead of failing in gnuplot on UERE figures with no bars ("No valid points in
// histogram"), which had hidden the cause behind "gnuplot failed".
TEST(StudyCli, EveryCaseFailingStillWritesTheReport) {
  const fs::path out = fresh("all_fail");
  const auto r = run("study --scene " + sceneWithAShortOrbit("all_fail_scene").string() + " --data-dir " + LNSS_SOURCE_DIR +
                     "/scenes --orbits SHORT --clocks CSAC --m 5 --duration-days 0.5 --no-reconcile --quiet --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(r.out.find("gnuplot failed"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_TRUE(j["cases"].empty());
  ASSERT_EQ(j["failures"].size(), 1u);
  EXPECT_TRUE(fs::exists(out / "report.html"));
}

TEST(StudyCli, BadSettingsAreRefusedWithExitCode2) {
  EXPECT_EQ(run("study --scene " + kPaper + " --orbits NOPE --out " + fresh("bad").string()).code, 2);
  EXPECT_EQ(run("study --scene " + kPaper + " --clocks QUARTZ --out " + fresh("bad").string()).code, 2);
  EXPECT_EQ(run("study --scene " + kPaper + " --m 0 --out " + fresh("bad").string()).code, 2);
}

// --navigate: one navigation run per orbit and clock, and the timing case at m = 5 with that
// solution's position error as the LNSS ephemeris error (oracle: the construction; the case's
// UERE uses the navigation RMS as s_eph, so it is at least that RMS).
TEST(StudyCli, NavigateFeedsTheNavigationErrorIntoTheTimingCases) {
  const fs::path out = fresh("navigate");
  ASSERT_EQ(run("study " + kSmall + " --no-plots --no-reconcile --navigate --out " + out.string()).code, 0);
  const auto j = nlohmann::json::parse(slurp(out / "results.json"));
  ASSERT_TRUE(j.contains("navigation"));
  ASSERT_EQ(j["navigation"].size(), 4u) << "2 orbits x 2 clocks at m = 5";
  for (const auto& n : j["navigation"]) {
    EXPECT_EQ(n["m"], 5);
    const double rms = n["navigation"]["rms_position_m"];
    EXPECT_GT(rms, 0.0);
    EXPECT_GE(n["lunar_uere_m"].get<double>(), rms);
    EXPECT_NE(n["error_model"].get<std::string>().find("+navigated"), std::string::npos);
    EXPECT_TRUE(fs::exists(out / "navigation" / (n["orbit"].get<std::string>() + "_" + n["clock"].get<std::string>()) / "summary.json"));
  }
  EXPECT_EQ(j["cases"].size(), 8u) << "the study's own cases are unchanged";
  EXPECT_NE(slurp(out / "tables.md").find("Orbit determination from Earth-GNSS"), std::string::npos);
}

// A scene with users: results.json "coverage" from the study's own UEREs (oracle: the
// construction — each LNSS satellite's UERE is its case's at [coverage] clock and m), its
// files in coverage/ and a table in tables.md; no timings in results.json.
TEST(StudyCli, AScenesUsersGetTheirCoverageFromTheStudysOwnUere) {
  const fs::path out = fresh("coverage");
  const std::string scene = std::string(LNSS_SOURCE_DIR) + "/scenes/south-pole.toml";
  ASSERT_EQ(run("study --scene " + scene + " --clocks CSAC --m 5 --duration-days 0.25 --no-plots --no-reconcile --quiet --out " +
                out.string())
                .code,
            0);
  const auto j = nlohmann::json::parse(slurp(out / "results.json"));
  ASSERT_TRUE(j.contains("coverage"));
  const auto& c = j["coverage"];
  EXPECT_GT(c["sites"].get<int>(), 700);
  EXPECT_FALSE(c.contains("coverage_s"));
  for (const auto& l : c["lnss"]) {
    bool found = false;
    for (const auto& k : j["cases"])
      if (k["orbit"] == l["name"] && k["clock"] == "CSAC" && k["m"] == 5) {
        EXPECT_DOUBLE_EQ(l["lunar_uere_m"].get<double>(), k["lunar_uere_m"].get<double>()) << l["name"];
        found = true;
      }
    EXPECT_TRUE(found) << l["name"];
  }
  EXPECT_TRUE(fs::exists(out / "coverage" / "sites.csv"));
  EXPECT_NE(slurp(out / "tables.md").find("Lunar-surface users"), std::string::npos);
}
