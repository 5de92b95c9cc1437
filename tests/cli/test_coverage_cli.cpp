// `lnss coverage` on the built binary: the contract's files on a short run of the shipped
// south-pole scene, and bad users refused with exit code 2 naming the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "lnss/render/image.hpp"
#include "run_cli.hpp"

namespace fs = std::filesystem;
using lnss_test::Result;
using lnss_test::run;
using lnss_test::slurp;

namespace {
const fs::path kScene = fs::path(LNSS_SOURCE_DIR) / "scenes" / "south-pole.toml";
}  // namespace

// Oracles: the contract (docs/guide.md, "lnss coverage") for the files and columns; for the
// figures what holds by construction: availability of >= 4 at most that of >= 1, PDOP at most
// GDOP, every LNSS satellite's UERE from its timing run at least the paper's budget without the
// clock (sqrt(0.15^2 + 3^2 + 0.1^2) = 3.005 m).
TEST(CoverageCli, WritesTheContractFilesForTheSouthPoleScene) {
  const fs::path out = fs::temp_directory_path() / "lnss_coverage_cli_ok";
  fs::remove_all(out);
  const Result r = run("coverage --scene " + kScene.string() + " --out " + out.string() + " --duration-days 0.25");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(slurp((out / "summary.json").string()));
  EXPECT_EQ(j["lnss"].size(), 6u);
  for (const auto& l : j["lnss"]) EXPECT_GE(l["lunar_uere_m"].get<double>(), 3.005) << l.dump();
  EXPECT_GT(j["sites"].get<int>(), 700);
  for (const char* k : {"South_Pole", "Shackleton", "Malapert"}) {
    ASSERT_TRUE(j["named_sites"].contains(k)) << k;
    EXPECT_TRUE(fs::exists(out / (std::string("series_") + k + ".csv"))) << k;
  }
  const auto& o = j["over_sites"];
  EXPECT_LE(o["availability_ge4_percent"]["max"].get<double>(), o["availability_ge1_percent"]["max"].get<double>());
  EXPECT_LE(o["pdop_mean"]["max"].get<double>(), o["gdop_mean"]["max"].get<double>());
  const std::string sites = slurp((out / "sites.csv").string());
  EXPECT_EQ(sites.substr(0, sites.find('\n')),
            "site,lat_deg,lon_deg,availability_ge1_percent,availability_ge4_percent,gdop_mean,pdop_mean,pdop_median,pdop_p95,"
            "hdop_mean,vdop_mean,tdop_mean,max_outage_s,position_error_p95_m");
  EXPECT_EQ(static_cast<int>(std::count(sites.begin(), sites.end(), '\n')), 1 + j["sites"].get<int>());
  const std::string series = slurp((out / "series_Shackleton.csv").string());
  EXPECT_EQ(static_cast<int>(std::count(series.begin(), series.end(), '\n')), 1 + j["epochs"].get<int>());
}

TEST(CoverageCli, RefusesBadUsersAndScenesWithoutThem) {
  const fs::path dir = fs::temp_directory_path() / "lnss_coverage_cli_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = slurp(kScene.string());
  const auto refused = [&](std::string text, const std::string& field) {
    std::ofstream(dir / "bad.toml") << text;
    const Result r = run("coverage --scene " + (dir / "bad.toml").string() + " --data-dir " + std::string(LNSS_SOURCE_DIR) +
                         "/scenes --out " + (dir / "out").string() + " --duration-days 0.1");
    EXPECT_EQ(r.code, 2) << field << ": " << r.out;
    EXPECT_NE(r.out.find(field), std::string::npos) << field << " in: " << r.out;
    EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
  };
  std::string lat = scene;
  lat.replace(lat.find("lat_deg = -89.67"), 16, "lat_deg = -91.0");
  refused(lat, "lat_deg");
  std::string mask = scene;
  mask.replace(mask.find("lon_deg = 129.78"), 16, "lon_deg = 129.78\nelevation_mask_deg = 90.0");
  refused(mask, "elevation_mask_deg");
  std::string bad_name = scene;
  bad_name.replace(bad_name.find("\"Malapert\""), 10, "\"Malapert massif\"");
  refused(bad_name, "name");
  // --terrain dem on a scene whose Moon is the sphere: the field named.
  {
    const Result r = run("coverage --scene " + kScene.string() + " --out " + (dir / "out").string() + " --terrain dem");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("shapes.moon"), std::string::npos) << r.out;
  }
  // --terrain dem on a polar cap that does not reach Malapert (-86°): refused before any work,
  // naming the site and the cap's coverage (tests/data/dem/south_cap reaches -88.04°).
  {
    std::string cap = scene;
    cap.replace(cap.find("moon = \"sphere\""), 15,
                "moon = \"dem\"\nmoon_dem = \"" + std::string(LNSS_TEST_DATA_DIR) + "/dem/south_cap.lbl\"");
    std::ofstream(dir / "cap.toml") << cap;
    const Result r = run("coverage --scene " + (dir / "cap.toml").string() + " --data-dir " + std::string(LNSS_SOURCE_DIR) +
                         "/scenes --out " + (dir / "out").string() + " --terrain dem --duration-days 0.1");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("users.lat_deg"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("'Malapert'"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("south_cap.img (lat <= -88.0"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
  }
  // No users at all: every [[users]] and the [user_grid] removed.
  std::string none = scene.substr(0, scene.find("[user_grid]"));
  refused(none, "users");
  // An empty constellation: every [[lnss]] and [[lnss_walker]] table removed (they all come
  // before [coverage]); the message names the constellation, not a parse error.
  const std::size_t a = scene.find("\n[[lnss"), b = scene.find("\n[coverage]");
  ASSERT_NE(a, std::string::npos);
  const std::string empty = scene.substr(0, a) + scene.substr(b);
  refused(empty, "at least one [[lnss]] satellite");
}

// --plots and --render: the maps and the render exist and are PNG files (gnuplot-nox and
// OSMesa are set-up dependencies).
TEST(CoverageCli, PlotsDrawTheMetricMaps) {
  const fs::path out = fs::temp_directory_path() / "lnss_coverage_cli_plots";
  fs::remove_all(out);
  const Result r = run("coverage --scene " + kScene.string() + " --out " + out.string() + " --duration-days 0.1 --plots --render");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* m : {"availability_ge4_percent", "pdop_mean", "pdop_median", "position_error_p95_m"}) {
    const std::string png = slurp((out / "plots" / (std::string("coverage_") + m + ".png")).string());
    ASSERT_GT(png.size(), 8u) << m;
    EXPECT_EQ(png.substr(1, 3), "PNG") << m;
  }
  // --render: the off-screen picture of the availability draped on the Moon (OSMesa), zoomed on
  // the polar grid: at the picture's centre (the pole, a grid site) the colour map's colours
  // (viridis is never grey: max - min channel > 40), near the left edge the grey lunar map
  // outside the grid (max - min < 12, the map is greyscale; the light is white).
  const std::string render = slurp((out / "coverage_render.png").string());
  ASSERT_GT(render.size(), 1000u);
  ASSERT_EQ(render.substr(1, 3), "PNG");
  const lnss::render::Image img = lnss::render::decodePng(render);
  auto spread = [&](int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    return std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
  };
  EXPECT_GT(spread(img.width / 2 + 40, img.height / 2 + 40), 40);
  EXPECT_LT(spread(30, img.height / 2), 12);
}

// Two MPI ranks split the grid and give the serial run's sites.csv byte for byte (oracle: the
// serial run; each site's metrics come from the same code, gathered as round-trip doubles).
TEST(CoverageCli, MpiTwoRanksMatchTheSerialRun) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed";
  const fs::path serial = fs::temp_directory_path() / "lnss_coverage_cli_serial", mpi = fs::temp_directory_path() / "lnss_coverage_cli_mpi";
  fs::remove_all(serial);
  fs::remove_all(mpi);
  const std::string args = " coverage --scene " + kScene.string() + " --duration-days 0.1 --out ";
  ASSERT_EQ(run(args.substr(1) + serial.string()).code, 0);
  const auto r = lnss_test::runCommand("mpirun --allow-run-as-root --oversubscribe -n 2 " + std::string(LNSS_CLI) + args + mpi.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp((serial / "sites.csv").string()), slurp((mpi / "sites.csv").string()));
  const auto a = nlohmann::json::parse(slurp((serial / "summary.json").string()));
  const auto b = nlohmann::json::parse(slurp((mpi / "summary.json").string()));
  EXPECT_EQ(a["over_sites"], b["over_sites"]);
  EXPECT_EQ(b["ranks"], 2);
}
