// `lnss navigate` on the built binary: the contract's two files on a short PCO run, bad input
// refused with exit code 2 naming the option, and a filter that cannot follow the truth reported
// as a divergence (exit 1, the epoch named, no summary written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <vector>

#include "lnss/orbit/oem.hpp"
#include "run_cli.hpp"

namespace fs = std::filesystem;
using lnss_test::Result;
using lnss_test::run;
using lnss_test::slurp;

namespace {
const fs::path kScenes = fs::path(LNSS_SOURCE_DIR) / "scenes";
}  // namespace

// Oracles: the contract (docs/guide.md, "lnss navigate") for the keys and columns; for the
// figures only what holds whatever the noise draw: a converged filter (its mean NEES within a
// factor 3 of the 8 states), the along- and across-Earth parts making up the position error
// (rms^2 = along^2 + across^2, 1e-9), and the navigation UERE at least the paper's 3 m
// assumption's when the position error exceeds 3 m, below it when not.
TEST(NavigateCli, WritesTheContractFilesForAShortPcoRun) {
  const fs::path out = fs::temp_directory_path() / "lnss_navigate_cli_ok";
  fs::remove_all(out);
  const Result r = run("navigate --scene " + (kScenes / "pco.toml").string() + " --out " + out.string() +
                       " --duration-days 1 --settle-s 21600 --runs 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(slurp((out / "summary.json").string()));
  for (const char* k : {"rms_position_m", "rms_velocity_mps", "rms_clock_bias_us", "position_error_p68_m",
                        "position_error_p95_m", "position_error_p997_m", "rms_along_earth_m", "rms_across_earth_m",
                        "mean_nees", "runs", "seeds", "settings", "filter_model", "lunar_uere_m", "provenance"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["seeds"].size(), 2u);
  EXPECT_GT(j["mean_nees"].get<double>(), 8.0 / 3.0);
  EXPECT_LT(j["mean_nees"].get<double>(), 8.0 * 3.0);
  const double rms = j["rms_position_m"], along = j["rms_along_earth_m"], across = j["rms_across_earth_m"];
  EXPECT_NEAR(rms * rms, along * along + across * across, 1e-9 * rms * rms);
  const double nav = j["lunar_uere_m"]["navigation"], paper = j["lunar_uere_m"]["with_paper_3m_ephemeris"];
  EXPECT_EQ(nav >= paper, rms >= 3.0);
  const std::string ts = slurp((out / "timeseries.csv").string());
  EXPECT_EQ(ts.substr(0, ts.find('\n')),
            "t_s,dx_m,dy_m,dz_m,position_3sigma_m,along_earth_m,velocity_error_mps,velocity_3sigma_mps,bias_error_m,"
            "bias_3sigma_m,nees,measurements");
  EXPECT_EQ(static_cast<int>(std::count(ts.begin(), ts.end(), '\n')), 1 + 1441);
}

// --solution-oem: the first run's solution as OEM 3.0 XML with its covariance. Oracles: the same
// run's timeseries.csv and `lnss orbit` (the truth: the scene's trajectory on the same span and
// step). The solution minus the truth is the series' position error (to the CSV's 6 significant
// digits: 1e-5 relative plus 1 mm), and 3 sqrt(trace P_rr) of each covariance matrix is the
// series' position_3sigma_m at its epoch (6 digits); a matrix every 2 h over 1 day: 13.
TEST(NavigateCli, WritesTheSolutionAsOemWithItsCovariance) {
  const fs::path out = fs::temp_directory_path() / "lnss_navigate_cli_oem";
  const fs::path truth = fs::temp_directory_path() / "lnss_navigate_cli_truth.oem";
  fs::remove_all(out);
  const std::string scene = (kScenes / "pco.toml").string();
  const Result r = run("navigate --scene " + scene + " --out " + out.string() +
                       " --duration-days 1 --settle-s 21600 --solution-oem --covariance-step-s 7200 --oem-version 3 --oem-format xml");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(run("orbit --scene " + scene + " --out " + truth.string() + " --duration-days 1 --step-s 60").code, 0);
  const lnss::orbit::OemFile sol = lnss::orbit::readOem((out / "solution.xml").string());
  const lnss::orbit::OemFile tru = lnss::orbit::readOem(truth.string());
  EXPECT_EQ(sol.header.version, "3.0");
  const auto& s = sol.segments.at(0);
  const auto& t = tru.segments.at(0);
  ASSERT_EQ(s.lines.size(), 1441u);
  ASSERT_EQ(t.lines.size(), s.lines.size());
  ASSERT_EQ(s.covariances.size(), 13u);
  std::vector<std::vector<double>> rows;
  {
    std::istringstream ts(slurp((out / "timeseries.csv").string()));
    std::string line;
    std::getline(ts, line);
    while (std::getline(ts, line)) {
      std::vector<double> v;
      std::istringstream ls(line);
      for (std::string cell; std::getline(ls, cell, ',');) v.push_back(std::stod(cell));
      rows.push_back(v);
    }
  }
  ASSERT_EQ(rows.size(), s.lines.size());
  for (std::size_t k = 0; k < s.lines.size(); k += 37) {
    ASSERT_EQ(s.lines[k].epoch, t.lines[k].epoch);
    const Eigen::Vector3d d = s.lines[k].pv.position_m - t.lines[k].pv.position_m;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(d[i], rows[k][1 + i], 1e-5 * std::abs(rows[k][1 + i]) + 1e-3) << k;
  }
  for (std::size_t c = 0; c < s.covariances.size(); ++c) {
    const std::size_t k = c * 120;
    EXPECT_EQ(s.covariances[c].epoch, s.lines[k].epoch);
    EXPECT_EQ(s.covariances[c].cov_ref_frame, "ICRF");
    const double three_sigma = 3.0 * std::sqrt(s.covariances[c].covariance_si.topLeftCorner<3, 3>().trace());
    EXPECT_NEAR(three_sigma, rows[k][4], 1e-5 * rows[k][4]) << c;
  }
  const auto j = nlohmann::json::parse(slurp((out / "summary.json").string()));
  EXPECT_EQ(j["solution_oem"], "solution.xml");
}

TEST(NavigateCli, RefusesBadInputAndReportsADivergence) {
  const fs::path out = fs::temp_directory_path() / "lnss_navigate_cli_bad";
  fs::remove_all(out);
  const std::string base = "navigate --scene " + (kScenes / "llo.toml").string() + " --out " + out.string();
  const Result clock = run(base + " --clock SUNDIAL");
  EXPECT_EQ(clock.code, 2) << clock.out;
  EXPECT_NE(clock.out.find("SUNDIAL"), std::string::npos) << clock.out;
  const Result model = run(base + " --error-model nonsense");
  EXPECT_EQ(model.code, 2);
  EXPECT_NE(model.out.find("--error-model"), std::string::npos) << model.out;
  EXPECT_EQ(run(base + " --runs 0").code, 2);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  // The LLO on a 2 x 2 field with no process noise: the truth's 50 x 50 field pulls it off by
  // kilometres within hours; the run stops, naming the epoch.
  const Result div = run(base + " --duration-days 0.5 --settle-s 3600 --gravity-degree 2 --q-accel 0");
  EXPECT_EQ(div.code, 1) << div.out;
  EXPECT_NE(div.out.find("diverged"), std::string::npos) << div.out;
  EXPECT_NE(div.out.find("UTC"), std::string::npos) << div.out;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

// A settling time as long as the span leaves no figures: refused naming settle_s, exit 2.
TEST(NavigateCli, RefusesASettlingTimeAsLongAsTheSpan) {
  const fs::path out = fs::temp_directory_path() / "lnss_navigate_cli_settle";
  fs::remove_all(out);
  const Result r = run("navigate --scene " + (kScenes / "pco.toml").string() + " --out " + out.string() + " --duration-days 0.5");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("settle_s"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}
