// The CLI contract of DESIGN.md, exercised on the built binary: outputs, exit codes (0 ok,
// 2 usage or input errors) and messages that name what was wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

#include "lnss/orbit/oem.hpp"
#include "run_cli.hpp"

namespace {

using lnss_test::Result;
using lnss_test::run;

const std::string kScene = std::string(LNSS_SOURCE_DIR) + "/scenes/paper.toml";

}  // namespace

TEST(Cli, HelpDocumentsEverySubcommand) {
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"ephemeris", "states", "check"}) EXPECT_NE(r.out.find(sub), std::string::npos);
  for (const char* sub : {"ephemeris", "states", "check"}) EXPECT_EQ(run(std::string(sub) + " --help").code, 0);
}

TEST(Cli, EphemerisMoonMatchesDe431AtTheContractEpoch) {
  const Result r = run("ephemeris --body moon --center earth --utc 2026-03-01T12:00:00 --ephemeris erfa");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["position_m"].size(), 3u);
  ASSERT_EQ(j["velocity_mps"].size(), 3u);
  // Oracle: swetest (DE431) at 2026-03-01T12:00:00 UTC, the row of that epoch in
  // tests/data/ephem/swetest_moon_geocentric.csv (x, y, z in au, ICRS axes).
  const double au = 149597870700.0;
  const double ref[3] = {-0.00179597845058244 * au, 0.00157443030445015 * au, 0.00078118305148919 * au};
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(j["position_m"][i].get<double>() - ref[i], 2);
  // ERFA Moon98 vs DE431 over 2024-2027: max 15.5 km (tests/data/ephem/README.md).
  EXPECT_LT(std::sqrt(d2), 15.5e3);
  const Result s = run("ephemeris --body moon --center earth --utc 2026-03-01T12:00:00");  // swisseph, the default
  ASSERT_EQ(s.code, 0) << s.out;
  const auto js = nlohmann::json::parse(s.out);
  d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(js["position_m"][i].get<double>() - ref[i], 2);
  EXPECT_LT(std::sqrt(d2), 1.0);  // same DE431 data as swetest: metre level or better
}

TEST(Cli, EphemerisOfSceneSatellites) {
  const Result g = run("ephemeris --scene " + kScene + " --satellite G13 --center earth --utc 2025-11-09T00:00:00");
  ASSERT_EQ(g.code, 0) << g.out;
  const auto j = nlohmann::json::parse(g.out);
  double r2 = 0;
  for (int i = 0; i < 3; ++i) r2 += std::pow(j["position_m"][i].get<double>(), 2);
  EXPECT_NEAR(std::sqrt(r2), 26560e3, 300e3);  // GPS semi-major axis, e < 0.03
  EXPECT_FALSE(j["provenance"]["files"].empty());
  const Result n = run("ephemeris --scene " + kScene +
                       " --satellite NRHO --center moon --frame EarthMoonRotating --utc '2025-11-08T23:22:07.10353 TDB'");
  ASSERT_EQ(n.code, 0) << n.out;
  const auto jn = nlohmann::json::parse(n.out);
  // The designed NRHO passes perilune near the paper's epoch (|r| = 4361 km there); the
  // corrected orbit is within the 4200-4800 km perilune band of the issue.
  double rn2 = 0;
  for (int i = 0; i < 3; ++i) rn2 += std::pow(jn["position_m"][i].get<double>(), 2);
  EXPECT_GT(std::sqrt(rn2), 4.2e6);
  EXPECT_LT(std::sqrt(rn2), 4.8e6);
  EXPECT_GT(jn["position_m"][2].get<double>(), 0.0);  // southern family: perilune over the north
}

// DESIGN.md contract: --satellite is case-insensitive, and LNSS names a scene's only LNSS
// satellite (the same state, to the bit, as its own name).
TEST(Cli, SatelliteNamesAreCaseInsensitiveAndLnssNamesTheOnlyOne) {
  const std::string llo = std::string(LNSS_SOURCE_DIR) + "/scenes/llo.toml";
  const std::string tail = " --center moon --utc 2025-11-09T01:00:00";
  const Result a = run("ephemeris --scene " + llo + " --satellite LLO" + tail);
  const Result b = run("ephemeris --scene " + llo + " --satellite lnss" + tail);
  const Result c = run("ephemeris --scene " + llo + " --satellite llo" + tail);
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(nlohmann::json::parse(a.out)["position_m"], nlohmann::json::parse(b.out)["position_m"]);
  EXPECT_EQ(nlohmann::json::parse(a.out)["position_m"], nlohmann::json::parse(c.out)["position_m"]);
  const Result g = run("ephemeris --scene " + kScene + " --satellite g13 --center earth --utc 2025-11-09T00:00:00");
  EXPECT_EQ(g.code, 0) << g.out;
  // In the four-satellite paper scene "LNSS" is ambiguous: refused, naming the choices.
  const Result amb = run("ephemeris --scene " + kScene + " --satellite LNSS" + tail);
  EXPECT_EQ(amb.code, 2) << amb.out;
  EXPECT_NE(amb.out.find("ELFO"), std::string::npos) << amb.out;
}

// An unknown subcommand is named, with the list of commands (CLI11 alone says "A subcommand is
// required").
TEST(Cli, AnUnknownSubcommandIsNamedAndTheCommandsListed) {
  const Result r = run("frobnicate --out x");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.out;
  for (const char* c : {"ephemeris", "visibility", "filter", "study", "render"})
    EXPECT_NE(r.out.find(c), std::string::npos) << c << " missing from: " << r.out;
}

TEST(Cli, BadInputIsExitCode2WithAMessageNamingIt) {
  struct Case { std::string args, needle; };
  for (const Case& c : {Case{"ephemeris --body moon --utc 2026-02-30T00:00:00", "day"},
                        Case{"ephemeris --body pluto --utc 2026-03-01", "pluto"},
                        Case{"ephemeris --body moon --center mars --utc 2026-03-01", "mars"},
                        Case{"ephemeris --satellite G01 --utc 2026-03-01", "--scene"},
                        Case{"ephemeris --scene " + kScene + " --satellite G99 --utc 2026-03-01", "satellite"},
                        Case{"ephemeris --scene /nonexistent.toml --body moon --utc 2026-03-01", "nonexistent"},
                        Case{"check " + std::string(LNSS_TEST_DATA_DIR) + "/time/scales.csv", "TOML"},
                        Case{"frobnicate", "subcommand"},
                        Case{"ephemeris --body moon --center moon --frame ITRF --utc 2026-03-01", "ITRF"}}) {
    SCOPED_TRACE(c.args);
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << r.out;
  }
}

TEST(Cli, StatesWritesEveryOutputAndNoTemporaries) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lnss_test_states";
  std::filesystem::remove_all(dir);
  const Result r = run("states --scene " + kScene + " --out " + dir.string() + " --duration-days 0.05 --step-s 600");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"bodies.csv", "gps.csv", "lnss.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["gps_satellites"], 31);
  EXPECT_EQ(j["gps_blocks"]["IIR"], 8);
  EXPECT_EQ(j["gps_blocks"]["IIR-M"], 7);
  EXPECT_EQ(j["gps_blocks"]["IIF"], 12);
  EXPECT_EQ(j["gps_blocks"]["III"], 4);
  EXPECT_EQ(j["epochs"], 8);
}

namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lnss_test_badinput";
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string sceneFor(const std::string& name, const std::string& source, const std::string& file,
                     const std::string& extra = "") {
  return writeFile(name + ".toml", "schema_version = 1\n[scenario]\nname = \"x\"\n"
                                   "start = \"2020-12-02T00:00:00\"\nduration_days = 1.0\nstep_s = 60.0\n"
                                   "[constellation]\nsource = \"" + source + "\"\nfile = \"" + file +
                                   "\"\n" + extra);
}

}  // namespace

TEST(Cli, MalformedConstellationFilesAreExitCode2NamingFileAndField) {
  const std::string catalog = std::string(LNSS_SOURCE_DIR) + "/tests/data/sgp4/gps_tle_20201201.txt";
  // A TLE whose line-1 checksum digit is wrong.
  std::ifstream in(catalog);
  std::string l0, l1, l2;
  std::getline(in, l0);
  std::getline(in, l1);
  std::getline(in, l2);
  if (l0.rfind("1 ", 0) == 0) {  // 2-line file: shift
    l2 = l1;
    l1 = l0;
    l0.clear();
  }
  l1.back() = l1.back() == '0' ? '1' : '0';
  const std::string tle = writeFile("bad_checksum.tle", (l0.empty() ? "" : l0 + "\n") + l1 + "\n" + l2 + "\n");
  const std::string cat = writeFile("catalog.txt", "G13  24876U  97035A  # GPS IIR-02  (SVN 43, NAVSTAR 43) 1997/07/23  OK\n");
  struct Case { std::string scene, needle; };
  const std::string yuma = writeFile("bad.yuma",
      "******** Week 278 almanac for PRN-02 ********\nID:                         02\n"
      "Health:                     000\nEccentricity:               zero\n");
  const std::string sp3 = writeFile("truncated.sp3", "#dP2023  4 25  0  0  0.00000000     289 ORBIT IGS14 HLM  IAC\n");
  for (const Case& c : {Case{sceneFor("tle", "tle", tle, "satellite_catalog = \"" + cat + "\"\n"), "checksum"},
                        Case{sceneFor("yuma", "yuma", yuma), "bad.yuma"},
                        Case{sceneFor("sp3", "sp3", sp3), "truncated.sp3"},
                        Case{sceneFor("none", "sem", "/nonexistent.al3"), "nonexistent"}}) {
    SCOPED_TRACE(c.scene);
    const Result r = run("check " + c.scene);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << r.out;
  }
}

TEST(Cli, OrbitWritesAnOemThatReadsBack) {
  const std::filesystem::path oem = std::filesystem::temp_directory_path() / "lnss_test_orbit.oem";
  std::filesystem::remove(oem);
  const Result r = run("orbit --scene " + std::string(LNSS_SOURCE_DIR) + "/scenes/llo.toml --out " +
                       oem.string() + " --duration-days 0.25 --step-s 120");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["satellites"].size(), 1u);
  // The LLO starts at 100 km altitude; over 6 h the lunar field moves it by a few km only.
  EXPECT_NEAR(j["satellites"][0]["min_altitude_km"].get<double>(), 100.0, 40.0);
  EXPECT_NEAR(j["satellites"][0]["max_altitude_km"].get<double>(), 100.0, 40.0);
  const lnss::orbit::OemFile f = lnss::orbit::readOem(oem.string());
  ASSERT_EQ(f.segments.size(), 1u);
  EXPECT_EQ(f.segments[0].metadata.object_name, "LLO");
  EXPECT_EQ(f.segments[0].metadata.center_name, "MOON");
  EXPECT_EQ(f.segments[0].lines.size(), 181u);  // 6 h / 120 s + 1
}

// --oem-version 3 --oem-format xml: the same trajectory as the KVN 2.0 file, bit for bit (oracle:
// the KVN file of the same run), in a 3.0 XML file that the reader (libxml2) takes back.
TEST(Cli, OrbitWritesOem3XmlWithTheSameStatesAsKvn2) {
  const std::filesystem::path kvn = std::filesystem::temp_directory_path() / "lnss_test_orbit_v2.oem";
  const std::filesystem::path xml = std::filesystem::temp_directory_path() / "lnss_test_orbit_v3.xml";
  const std::string args = "orbit --scene " + std::string(LNSS_SOURCE_DIR) + "/scenes/llo.toml --duration-days 0.05 --step-s 120 --out ";
  ASSERT_EQ(run(args + kvn.string()).code, 0);
  const Result r = run(args + xml.string() + " --oem-version 3 --oem-format xml");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["oem_format"], "xml");
  const lnss::orbit::OemFile a = lnss::orbit::readOem(kvn.string()), b = lnss::orbit::readOem(xml.string());
  EXPECT_EQ(b.header.version, "3.0");
  ASSERT_EQ(a.segments.at(0).lines.size(), b.segments.at(0).lines.size());
  for (std::size_t i = 0; i < a.segments[0].lines.size(); ++i) {
    EXPECT_EQ(a.segments[0].lines[i].pv.position_m, b.segments[0].lines[i].pv.position_m);
    EXPECT_EQ(a.segments[0].lines[i].pv.velocity_mps, b.segments[0].lines[i].pv.velocity_mps);
  }
  EXPECT_EQ(run(args + xml.string() + " --oem-version 4").code, 2);
}

TEST(Cli, OrbitRefusesAnUnknownSatellite) {
  const Result r = run("orbit --scene " + kScene + " --satellite XYZ --out /tmp/never.oem");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("ELFO"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists("/tmp/never.oem"));
}

TEST(Cli, AnOemFromAnotherToolFliesAsAnLnssOrbit) {
  // lnss writes an OEM; a scene then takes it back as `orbit = "oem"`, as a GMAT/STK/Orekit
  // trajectory would come in. At the OEM's own nodes the state must come back to the print
  // precision of the file (shortest round-trip doubles: exact), through MoonInertial.
  const std::filesystem::path oem = std::filesystem::temp_directory_path() / "lnss_test_in.oem";
  const Result w = run("orbit --scene " + std::string(LNSS_SOURCE_DIR) + "/scenes/pco.toml --out " +
                       oem.string() + " --duration-days 0.5 --step-s 600");
  ASSERT_EQ(w.code, 0) << w.out;
  const std::string scene = writeFile("oem_scene.toml",
      "schema_version = 1\n[scenario]\nname = \"x\"\nstart = \"2025-11-09T00:00:00\"\nduration_days = 0.25\n"
      "step_s = 60.0\n[constellation]\nsource = \"tle\"\nfile = \"/usr/share/rtklib/TLE_20201201txt.txt\"\n"
      "satellite_catalog = \"/usr/share/rtklib/TLE_GNSS_SATNO.txt\"\n"
      "[[lnss]]\nname = \"IMPORTED\"\norbit = \"oem\"\nfile = \"" + oem.string() + "\"\nobject_name = \"PCO\"\n");
  const Result a = run("ephemeris --scene " + scene + " --satellite IMPORTED --center moon --utc 2025-11-09T01:00:00");
  ASSERT_EQ(a.code, 0) << a.out;
  const lnss::orbit::OemFile f = lnss::orbit::readOem(oem.string());
  const auto& line = f.segments.at(0).lines.at(6);  // 01:00 UTC at 600 s
  const auto j = nlohmann::json::parse(a.out);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(j["position_m"][i].get<double>(), line.pv.position_m[i]);
  // A bad OEM or gravity file is caught by `check`, before any propagation.
  const std::string bad_oem = writeFile("bad.oem", "CCSDS_OEM_VERS = 2.0\nCREATION_DATE = 2025-01-01T00:00:00\n"
                                                   "ORIGINATOR = x\nMETA_START\nOBJECT_NAME = A\n");
  std::string text = std::string(std::istreambuf_iterator<char>(std::ifstream(scene).rdbuf()), {});
  const std::string bad_scene = writeFile("bad_oem_scene.toml", text.replace(text.find(oem.string()), oem.string().size(), bad_oem));
  const Result b = run("check " + bad_scene);
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_NE(b.out.find("bad.oem"), std::string::npos) << b.out;
  const std::string bad_grav = writeFile("bad.gfc", "product_type gravity_field\nmax_degree 2\nend_of_head\ngfc 2 0 x 0\n");
  const std::string grav_scene = writeFile("bad_grav_scene.toml",
      "schema_version = 1\n[scenario]\nname = \"x\"\nstart = \"2025-11-09T00:00:00\"\nduration_days = 0.25\n"
      "step_s = 60.0\n[constellation]\nsource = \"tle\"\nfile = \"/usr/share/rtklib/TLE_20201201txt.txt\"\n"
      "satellite_catalog = \"/usr/share/rtklib/TLE_GNSS_SATNO.txt\"\n[propagation]\ngravity_file = \"" + bad_grav +
      "\"\ngravity_degree = 2\n");
  const Result g = run("check " + grav_scene);
  EXPECT_EQ(g.code, 2) << g.out;
  EXPECT_NE(g.out.find("bad.gfc"), std::string::npos) << g.out;
}

TEST(Cli, AMoonMeshIsCheckedAndAWronglyScaledOneRefused) {
  // An icosahedron with vertices on a 1737.4 radius sphere, written in km (OBJ, 1-based faces).
  const double t = (1.0 + std::sqrt(5.0)) / 2.0, k = 1737.4 / std::sqrt(1.0 + t * t);
  const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int f[20][3] = {{1, 12, 6}, {1, 6, 2}, {1, 2, 8}, {1, 8, 11}, {1, 11, 12}, {2, 6, 10}, {6, 12, 5},
                        {12, 11, 3}, {11, 8, 7}, {8, 2, 9}, {4, 10, 5}, {4, 5, 3}, {4, 3, 7}, {4, 7, 9},
                        {4, 9, 10}, {5, 10, 6}, {3, 5, 12}, {7, 3, 11}, {9, 7, 8}, {10, 9, 2}};
  std::string obj;
  char line[128];
  for (const auto& p : v) {
    std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", p[0] * k, p[1] * k, p[2] * k);
    obj += line;
  }
  for (const auto& q : f) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", q[0], q[1], q[2]);
    obj += line;
  }
  const std::string mesh = writeFile("moon_km.obj", obj);
  auto scene = [&](const char* units) {
    return writeFile(std::string("mesh_") + units + ".toml",
        "schema_version = 1\n[scenario]\nname = \"x\"\nstart = \"2025-11-09T00:00:00\"\nduration_days = 1.0\n"
        "step_s = 60.0\n[constellation]\nsource = \"tle\"\nfile = \"/usr/share/rtklib/TLE_20201201txt.txt\"\n"
        "satellite_catalog = \"/usr/share/rtklib/TLE_GNSS_SATNO.txt\"\n[shapes]\nmoon = \"mesh\"\nmoon_mesh = \"" +
        mesh + "\"\nmoon_mesh_units = \"" + units + "\"\n");
  };
  const Result ok = run("check " + scene("km"));
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("20 triangles"), std::string::npos) << ok.out;
  const Result bad = run("check " + scene("m"));  // the same file read as metres: 1000x too small
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("1000"), std::string::npos) << bad.out;
}

TEST(Cli, GalileoSatellitesOfTheSameTleSourceAreStates) {
  // [constellation] systems = ["GPS", "Galileo"]: the catalogue's E rows with the same TLE file
  // (issue 15). Oracle for the SGP4 states: Sgp4.MatchesPythonSgp4_Galileo24Sats7Days; here the
  // plumbing and the orbit's size (Galileo a = 29 600 km, e < 0.002 once in its slot; E18 and
  // E14, the eccentric 2014 launches, are not among the catalogue's active rows).
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("lnss_cli_galileo_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string scene = lnss_test::slurp(std::string(LNSS_SOURCE_DIR) + "/scenes/elfo.toml");
  const auto at = scene.find("source = \"tle\"");
  ASSERT_NE(at, std::string::npos);
  scene.insert(at, "systems = [\"GPS\", \"Galileo\"]\n");
  std::ofstream(dir / "gal.toml") << scene;
  const std::string base = "ephemeris --scene " + (dir / "gal.toml").string() + " --data-dir " + LNSS_SOURCE_DIR +
                           "/scenes --center earth --utc 2025-11-09T00:00:00 --satellite ";
  const Result e = run(base + "E11");
  ASSERT_EQ(e.code, 0) << e.out;
  const auto j = nlohmann::json::parse(e.out);
  double r2 = 0;
  for (int i = 0; i < 3; ++i) r2 += std::pow(j["position_m"][i].get<double>(), 2);
  EXPECT_NEAR(std::sqrt(r2), 29600e3, 100e3);
  EXPECT_EQ(run(base + "G13").code, 0);  // GPS as before
  const Result bad = run(base + "E40");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("E11"), std::string::npos) << "lists the scene's satellites: " << bad.out;
  // lnss states tabulates them too (galileo.csv, GCRF), and lnss check counts them.
  const std::filesystem::path states = dir / "states";
  ASSERT_EQ(run("states --scene " + (dir / "gal.toml").string() + " --data-dir " + LNSS_SOURCE_DIR +
                "/scenes --duration-days 0.01 --step-s 300 --out " + states.string()).code, 0);
  const auto sj = nlohmann::json::parse(lnss_test::slurp((states / "summary.json").string()));
  EXPECT_EQ(sj["galileo_satellites"], 24);
  const std::string gcsv = lnss_test::slurp((states / "galileo.csv").string());
  EXPECT_EQ(static_cast<int>(std::count(gcsv.begin(), gcsv.end(), '\n')), 1 + 24 * sj["epochs"].get<int>());
  const Result chk = run("check " + (dir / "gal.toml").string() + " --data-dir " + LNSS_SOURCE_DIR + "/scenes");
  ASSERT_EQ(chk.code, 0) << chk.out;
  EXPECT_EQ(nlohmann::json::parse(chk.out)["galileo_satellites"], 24);
  // Without the system the same name is not a satellite of the scene.
  EXPECT_EQ(run("ephemeris --scene " + kScene + " --satellite E11 --utc 2025-11-09T00:00:00").code, 2);
  // An unknown system, or Galileo from a GPS almanac, names the field.
  std::string unknown = scene;
  unknown.replace(unknown.find("\"Galileo\""), 9, "\"BeiDou\"");
  std::ofstream(dir / "unknown.toml") << unknown;
  const Result u = run("check " + (dir / "unknown.toml").string() + " --data-dir " + LNSS_SOURCE_DIR + "/scenes");
  EXPECT_EQ(u.code, 2);
  EXPECT_NE(u.out.find("constellation.systems"), std::string::npos) << u.out;
  std::filesystem::remove_all(dir);
}

TEST(Cli, GalileoTransmitsThroughVisibilityAndItsSettingsAreRefusedWithoutIt) {
  // With Galileo the visibility stage transmits from both systems (issue 15): schedule rows and
  // intervals carry the system and Galileo's IOV/FOC blocks, the summary has metrics per system
  // (oracle for the numbers: the module tests; here the plumbing and the contract).
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("lnss_cli_galileo_tx_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string elfo = lnss_test::slurp(std::string(LNSS_SOURCE_DIR) + "/scenes/elfo.toml");
  std::string scene = elfo;
  scene.insert(scene.find("source = \"tle\""), "systems = [\"GPS\", \"Galileo\"]\n");
  std::ofstream(dir / "gal.toml") << scene;
  const std::string data = " --data-dir " + std::string(LNSS_SOURCE_DIR) + "/scenes";
  const Result v = run("visibility --scene " + (dir / "gal.toml").string() + data + " --duration-days 0.1 --out " + (dir / "vis").string());
  ASSERT_EQ(v.code, 0) << v.out;
  const auto j = nlohmann::json::parse(lnss_test::slurp((dir / "vis" / "summary.json").string()));
  EXPECT_EQ(j["gps_satellites"], 31);
  EXPECT_EQ(j["gnss_satellites"], 55);
  ASSERT_TRUE(j.contains("by_system"));
  EXPECT_EQ(j["by_system"]["Galileo"]["satellites"], 24);
  EXPECT_LE(j["by_system"]["GPS"]["visible_ge4_percent"].get<double>(), j["visible_ge4_percent"].get<double>());
  const std::string sched = lnss_test::slurp((dir / "vis" / "schedule.csv").string());
  EXPECT_NE(sched.find(",FOC,"), std::string::npos);
  EXPECT_NE(sched.find(",Galileo\n"), std::string::npos);
  EXPECT_NE(lnss_test::slurp((dir / "vis" / "intervals.csv").string()).find(",Galileo\n"), std::string::npos);
  // lnss filter reads the mixed schedule back.
  EXPECT_EQ(run("filter --schedule " + (dir / "vis" / "schedule.csv").string() + " --clock CSAC --m 5 --out " + (dir / "f").string()).code, 0);
  // Galileo settings in a GPS-only scene, and a GPS block in the Galileo model: exit 2, field named.
  const auto refused = [&](const std::string& text, const std::string& field) {
    std::ofstream(dir / "bad.toml") << text;
    const Result r = run("check " + (dir / "bad.toml").string() + data);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(field), std::string::npos) << field << " in: " << r.out;
  };
  refused(elfo + "\n[galileo_antennas]\ntx_power_offset_db = 1.0\n", "galileo_antennas");
  std::string thr = elfo;
  thr.insert(thr.find("cn0_threshold_dbhz"), "galileo_cn0_threshold_dbhz = 18.0\n");
  refused(thr, "galileo_cn0_threshold_dbhz");
  std::string model = lnss_test::slurp(std::string(LNSS_SOURCE_DIR) + "/scenes/antennas/galileo_e1_blocks.toml");
  model.replace(model.find("name = \"IOV\""), 12, "name = \"IIR\"");
  std::ofstream(dir / "gal_blocks.toml") << model;
  refused(scene + "\n[galileo_antennas]\nmodel = \"" + (dir / "gal_blocks.toml").string() + "\"\n", "block.name");
  std::filesystem::remove_all(dir);
}
