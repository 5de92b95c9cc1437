// Scene loader: the shipped scenes load, and every kind of schema violation is reported with
// the file, the line and the dotted field. Oracle: the schema in lnss/scene/scene.hpp and the
// paper's numbers (DESIGN.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/scene/scene.hpp"

using namespace lnss;
using namespace lnss::scene;

namespace {

const std::string kScenes = std::string(LNSS_SOURCE_DIR) + "/scenes";

// A minimal valid scene; tests splice faults into it.
std::string minimal(const std::string& extra = "", const std::string& scenario_extra = "") {
  return "schema_version = 1\n"
         "[scenario]\nname = \"t\"\nstart = \"2025-11-09T00:00:00\"\nduration_days = 1.0\nstep_s = 60.0\n" +
         scenario_extra +
         "[constellation]\nsource = \"yuma\"\nfile = \"" + std::string(LNSS_TEST_DATA_DIR) +
         "/time/scales.csv\"\n" + extra;
}

InputError parseError(const std::string& text) {
  try {
    parseScene(text, "bad.toml", ".");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return InputError("", 0, "", "");
}

}  // namespace

TEST(SceneFiles, PaperSceneHasTheCaseStudyNumbers) {
  const SceneSettings s = loadScene(kScenes + "/paper.toml");
  EXPECT_EQ(s.scenario.start, Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC));
  EXPECT_EQ(s.scenario.duration, Duration::days(61.0));
  EXPECT_EQ(s.scenario.step, Duration::seconds(60.0));
  ASSERT_EQ(s.lnss.size(), 4u);
  ASSERT_NE(s.findLnss("ELFO"), nullptr);
  const auto& elfo = std::get<KeplerianOrbit>(s.findLnss("ELFO")->orbit);
  EXPECT_DOUBLE_EQ(elfo.semi_major_axis_m, 9750.5e3);
  EXPECT_DOUBLE_EQ(elfo.eccentricity, 0.7);
  EXPECT_NEAR(elfo.inclination_rad / units::kDegree, 63.5, 1e-12);
  EXPECT_DOUBLE_EQ(std::get<KeplerianOrbit>(s.findLnss("LLO")->orbit).semi_major_axis_m, 1837.4e3);  // 100 km above 1737.4 km
  const CartesianOrbit& nrho = std::get<NrhoOrbit>(s.findLnss("NRHO")->orbit).phase;
  EXPECT_EQ(nrho.frame, FrameId::EarthMoonRotating);
  EXPECT_EQ(nrho.epoch.toIso8601(TimeScale::TDB, 5), "2025-11-08T23:22:07.10353");
  // |r| = sqrt(125.952^2 + 120.961^2 + 4357.681^2) km = 4361.1786 km (DESIGN.md: 4361 km).
  EXPECT_NEAR(nrho.position_m.norm(), 4361.1786e3, 0.1);
  EXPECT_EQ(s.constellation.expected_count, 31);
}

TEST(SceneFiles, SingleOrbitScenesLoad) {
  for (const char* n : {"elfo", "nrho", "llo", "pco"}) {
    SCOPED_TRACE(n);
    const SceneSettings s = loadScene(kScenes + "/" + n + ".toml");
    ASSERT_EQ(s.lnss.size(), 1u);
    EXPECT_EQ(s.scenario.duration, Duration::days(61.0));
  }
}

TEST(SceneSchema, UnknownKeyNamesFileLineAndField) {
  const InputError e = parseError(minimal("", "colour = \"blue\"\n"));
  EXPECT_EQ(e.file(), "bad.toml");
  EXPECT_EQ(e.line(), 7u);
  EXPECT_EQ(e.field(), "scenario.colour");
}

TEST(SceneSchema, WrongTypeMissingFieldAndRangeAreAllReported) {
  std::string text = minimal("[[lnss]]\nname = \"X\"\norbit = \"keplerian\"\naltitude_km = \"high\"\n"
                             "eccentricity = 1.5\ninclination_deg = 10\nraan_deg = 0\narg_periapsis_deg = 0\n");
  const InputError e = parseError(text);
  const std::string what = e.what();
  EXPECT_NE(what.find("lnss[0].altitude_km"), std::string::npos) << what;
  EXPECT_NE(what.find("lnss[0].eccentricity"), std::string::npos) << what;
  EXPECT_NE(what.find("lnss[0].mean_anomaly_deg"), std::string::npos) << what;  // missing
  EXPECT_NE(what.find("problems"), std::string::npos) << what;
}

TEST(SceneSchema, PerilunInsideTheMoonIsRefused) {
  const InputError e = parseError(minimal(
      "[[lnss]]\nname = \"X\"\norbit = \"keplerian\"\nsemi_major_axis_km = 3000\neccentricity = 0.5\n"
      "inclination_deg = 10\nraan_deg = 0\narg_periapsis_deg = 0\nmean_anomaly_deg = 0\n"));
  EXPECT_EQ(e.field(), "lnss[0].eccentricity");
  EXPECT_NE(std::string(e.what()).find("periapsis"), std::string::npos);
}

TEST(SceneSchema, BadEpochAndMissingFileAreNamed) {
  std::string text = minimal();
  text.replace(text.find("2025-11-09T00:00:00"), 19, "2025-11-31T00:00:00");
  EXPECT_EQ(parseError(text).field(), "scenario.start");
  std::string text2 = minimal();
  text2.replace(text2.find("/time/scales.csv"), 16, "/time/nope.csv");
  const InputError e2 = parseError(text2);
  EXPECT_EQ(e2.field(), "constellation.file");
  EXPECT_NE(std::string(e2.what()).find("tried"), std::string::npos);
}

// Issue 14: no [ephemeris] table, or no backend key, means "swisseph"; the shipped scenes say
// theirs explicitly. Oracle: the schema (scene.hpp) and the scene files.
TEST(SceneSchema, SwissEphemerisIsTheDefaultBackend) {
  if (!std::filesystem::is_regular_file("/usr/share/libswe/ephe/semo_18.se1"))
    GTEST_SKIP() << "Swiss Ephemeris files not installed (Debian swe-basic-data)";
  EXPECT_EQ(parseScene(minimal(), "t.toml", ".").ephemeris.backend, EphemerisChoice::Backend::SwissEph);
  EXPECT_EQ(parseScene(minimal("[ephemeris]\nswiss_ephemeris_dir = \"/usr/share/libswe/ephe\"\n"), "t.toml", ".")
                .ephemeris.backend,
            EphemerisChoice::Backend::SwissEph);
  EXPECT_EQ(parseScene(minimal("[ephemeris]\nbackend = \"erfa\"\n"), "t.toml", ".").ephemeris.backend,
            EphemerisChoice::Backend::Erfa);
  for (const char* n : {"paper", "elfo", "nrho", "llo", "pco"}) {
    SCOPED_TRACE(n);
    EXPECT_EQ(loadScene(kScenes + "/" + n + ".toml").ephemeris.backend, EphemerisChoice::Backend::SwissEph);
  }
}

// Missing Swiss Ephemeris files are refused at load, naming the field and both remedies.
TEST(SceneSchema, MissingSwissEphemerisFilesNameTheFieldAndTheRemedies) {
  const auto dir = std::filesystem::temp_directory_path() / "lnss_scene_empty_ephe";
  std::filesystem::create_directories(dir);
  const InputError e = parseError(minimal("[ephemeris]\nswiss_ephemeris_dir = \"" + dir.string() + "\"\n"));
  EXPECT_EQ(e.field(), "ephemeris.swiss_ephemeris_dir");
  const std::string msg = e.what();
  for (const char* want : {"semo_18.se1", "sepl_18.se1", "swe-basic-data", "\"erfa\""})
    EXPECT_NE(msg.find(want), std::string::npos) << want << " not in: " << msg;
  const InputError g = parseError(minimal("[ephemeris]\nbackend = \"swisseph\"\nswiss_ephemeris_dir = \"/nonexistent/ephe\"\n"));
  EXPECT_EQ(g.field(), "ephemeris.swiss_ephemeris_dir");
  EXPECT_NE(std::string(g.what()).find("swe-basic-data"), std::string::npos) << g.what();
  // The same directory is fine for the ERFA fallback, which reads no files.
  EXPECT_NO_THROW(parseScene(minimal("[ephemeris]\nbackend = \"erfa\"\nswiss_ephemeris_dir = \"" + dir.string() + "\"\n"),
                             "t.toml", "."));
  std::filesystem::remove(dir);
}

TEST(SceneSchema, TomlSyntaxErrorGivesTheLine) {
  const InputError e = parseError("schema_version = 1\n[scenario\nname = 1\n");
  EXPECT_EQ(e.line(), 2u);
}

TEST(SceneSchema, DuplicateLnssNamesAndGpsLikeNamesAreRefused) {
  const std::string sat = "[[lnss]]\nname = \"A\"\norbit = \"keplerian\"\naltitude_km = 100\neccentricity = 0\n"
                          "inclination_deg = 10\nraan_deg = 0\narg_periapsis_deg = 0\nmean_anomaly_deg = 0\n";
  EXPECT_EQ(parseError(minimal(sat + sat)).field(), "lnss.name");
  std::string g = sat;
  g.replace(g.find("\"A\""), 3, "\"G05\"");
  EXPECT_EQ(parseError(minimal(g)).field(), "lnss.name");
}

TEST(SceneSchema, SatelliteNamesResolveCaseInsensitivelyAndLnssNamesTheOnlyOne) {
  const SceneSettings paper = loadScene(kScenes + "/paper.toml");
  EXPECT_EQ(paper.resolveLnss("elfo").name, "ELFO");
  EXPECT_EQ(paper.resolveLnss("Nrho").name, "NRHO");
  // "LNSS" means the only LNSS satellite; the paper scene has four, so it is refused, naming them.
  try {
    (void)paper.resolveLnss("LNSS", "--satellite");
    ADD_FAILURE() << "LNSS accepted in a four-satellite scene";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--satellite");
    EXPECT_NE(std::string(e.what()).find("ELFO, NRHO, LLO, PCO"), std::string::npos) << e.what();
  }
  const SceneSettings one = loadScene(kScenes + "/llo.toml");
  EXPECT_EQ(one.resolveLnss("lnss").name, "LLO");
  EXPECT_EQ(one.resolveLnss("LNSS").name, "LLO");
  EXPECT_THROW((void)one.resolveLnss("G13"), InputError);
}

TEST(SceneSchema, PropagationSectionAndNrhoOrbit) {
  const SceneSettings s = loadScene(kScenes + "/paper.toml");
  EXPECT_EQ(s.propagation.model, PropagationChoice::Model::Numerical);
  EXPECT_TRUE(s.propagation.earth_third_body);
  EXPECT_TRUE(s.propagation.sun_third_body);
  EXPECT_FALSE(s.propagation.solar_radiation_pressure);
  EXPECT_EQ(s.propagation.output_step, Duration::seconds(60.0));
  ASSERT_NE(s.findLnss("NRHO"), nullptr);
  ASSERT_TRUE(std::holds_alternative<NrhoOrbit>(s.findLnss("NRHO")->orbit));
  const NrhoOrbit& nrho = std::get<NrhoOrbit>(s.findLnss("NRHO")->orbit);
  EXPECT_DOUBLE_EQ(nrho.perilune_radius_m, 4.5e6);
  EXPECT_FALSE(nrho.hold_period_band);
  const std::string held = "[[lnss]]\nname = \"N\"\norbit = \"nrho\"\nepoch = \"2025-11-09T00:00:00\"\n"
                           "frame = \"EarthMoonRotating\"\nposition_km = [0, 0, 4500]\nvelocity_kmps = [0, 1.4, 0]\n";
  EXPECT_TRUE(std::get<NrhoOrbit>(parseScene(minimal(held + "hold_period_band = true\n"), "held.toml", ".").findLnss("N")->orbit)
                  .hold_period_band);
  EXPECT_EQ(parseError(minimal(held + "hold_period_band = 1\n")).field(), "lnss[0].hold_period_band");
  // Bad values are named.
  EXPECT_EQ(parseError(minimal("[propagation]\ngravity_degree = 300\n")).field(), "propagation.gravity_degree");
  EXPECT_EQ(parseError(minimal("[propagation]\ngravity_degree = 8\ngravity_order = 9\n")).field(),
            "propagation.gravity_order");
  EXPECT_EQ(parseError(minimal("[propagation]\nmodel = \"magic\"\n")).field(), "propagation.model");
  EXPECT_EQ(s.propagation.integrator, PropagationChoice::Integrator::Auto);  // the default
  EXPECT_EQ(s.propagation.abm_step_s, 0.0);
  const SceneSettings rkf = parseScene(minimal("[propagation]\nintegrator = \"rkf78\"\n"), "rkf.toml", ".");
  EXPECT_EQ(rkf.propagation.integrator, PropagationChoice::Integrator::Rkf78);
  const SceneSettings abm = parseScene(minimal("[propagation]\nintegrator = \"abm\"\nabm_step_s = 15\n"), "abm.toml", ".");
  EXPECT_EQ(abm.propagation.integrator, PropagationChoice::Integrator::Abm);
  EXPECT_EQ(abm.propagation.abm_step_s, 15.0);
  EXPECT_EQ(parseError(minimal("[propagation]\nintegrator = \"euler\"\n")).field(), "propagation.integrator");
  EXPECT_EQ(parseError(minimal("[propagation]\nintegrator = 78\n")).field(), "propagation.integrator");
  EXPECT_EQ(parseError(minimal("[propagation]\nabm_step_s = 0\n")).field(), "propagation.abm_step_s");
  EXPECT_EQ(parseError(minimal("[[lnss]]\nname = \"N\"\norbit = \"nrho\"\nepoch = \"2025-11-09T00:00:00\"\n"
                               "frame = \"EarthMoonRotating\"\nposition_km = [0, 0, 4500]\n"
                               "velocity_kmps = [0, 1.4, 0]\nperilune_radius_km = 1000\n"))
                .field(),
            "lnss[0].perilune_radius_km");
}

TEST(SceneSchema, ShapesSection) {
  const SceneSettings d = parseScene(minimal(), "ok.toml", ".");
  EXPECT_EQ(d.shapes.moon, ShapesChoice::Moon::Sphere);
  EXPECT_EQ(d.shapes.earth_grazing_altitude_m, 0.0);
  const SceneSettings s = parseScene(minimal("[shapes]\nearth_grazing_altitude_km = 80\nmoon_mesh_level = 4\n"), "ok.toml", ".");
  EXPECT_DOUBLE_EQ(s.shapes.earth_grazing_altitude_m, 80e3);
  EXPECT_EQ(s.shapes.moon_mesh_level, 4);
  EXPECT_EQ(parseError(minimal("[shapes]\nmoon = \"cheese\"\n")).field(), "shapes.moon");
  EXPECT_EQ(parseError(minimal("[shapes]\nmoon = \"dem\"\n")).field(), "shapes.moon_dem");
  // moon_dem: one label or an array of them (a global grid and polar caps), each resolved.
  const std::string caps = std::string(LNSS_TEST_DATA_DIR) + "/dem/";
  const SceneSettings two = parseScene(minimal("[shapes]\nmoon = \"dem\"\nmoon_dem = [\"" + caps + "south_cap.lbl\", \"" + caps +
                                               "north_cap.lbl\"]\n"), "ok.toml", ".");
  ASSERT_EQ(two.shapes.moon_dem.size(), 2u);
  EXPECT_EQ(two.shapes.moon_dem[1].filename(), "north_cap.lbl");
  EXPECT_EQ(parseError(minimal("[shapes]\nmoon = \"dem\"\nmoon_dem = []\n")).field(), "shapes.moon_dem");
  EXPECT_EQ(parseError(minimal("[shapes]\nmoon = \"dem\"\nmoon_dem = [\"" + caps + "south_cap.lbl\", 3]\n")).field(), "shapes.moon_dem");
  EXPECT_EQ(parseError(minimal("[shapes]\nmoon = \"dem\"\nmoon_dem = [\"nowhere.lbl\"]\n")).field(), "shapes.moon_dem");
  EXPECT_EQ(parseError(minimal("[shapes]\nmoon_mesh_units = \"furlong\"\n")).field(), "shapes.moon_mesh_units");
}

TEST(SceneSchema, ErrorModelSection) {
  // The named models and their overrides (oracle: timing/error_model.hpp's defaults).
  const SceneSettings absent = parseScene(minimal(), "ok.toml", ".");
  EXPECT_TRUE(absent.error_model.isPaper());
  const SceneSettings s = parseScene(minimal("[error_model]\nname = \"realistic\"\ngps_tau_s = 3600\nclock_states = 3\n"
                                             "correlated_handling = \"white\"\n"),
                                     "ok.toml", ".");
  EXPECT_EQ(s.error_model.name, "realistic");
  EXPECT_EQ(s.error_model.gps_range_m.tau_s, 3600.0);
  EXPECT_EQ(s.error_model.lnss_position_m.sigma, 3.0);
  EXPECT_EQ(s.error_model.relativity, timing::RelativityHandling::Modelled);
  EXPECT_EQ(s.error_model.handling, timing::CorrelatedHandling::White);
  EXPECT_EQ(s.clock_states, 3);
  EXPECT_EQ(loadScene(kScenes + "/paper.toml").error_model.name, "realistic");
  // Bad values name the field and the line: a negative sigma, a zero tau, an unknown model,
  // an unknown relativity handling, 4 clock states.
  const InputError e = parseError(minimal("[error_model]\nname = \"wishful\"\ngps_sigma_m = -1.0\nlnss_position_tau_s = 0\n"
                                          "relativity = \"maybe\"\nclock_states = 4\n"));
  const std::string what = e.what();
  for (const char* field : {"error_model.name", "error_model.gps_sigma_m", "error_model.lnss_position_tau_s",
                            "error_model.relativity", "error_model.clock_states"})
    EXPECT_NE(what.find(field), std::string::npos) << field << " in " << what;
  EXPECT_NE(what.find("bad.toml:12"), std::string::npos) << "the line of gps_sigma_m: " << what;
}

TEST(SceneSchema, ConstellationSystems) {
  // Oracle: the schema (scene.hpp): GPS by default; Galileo from a TLE, RINEX or SP3 source.
  EXPECT_FALSE(parseScene(minimal(), "ok.toml", ".").constellation.galileo);
  std::string tle = minimal();
  tle.replace(tle.find("source = \"yuma\""), 15, "source = \"sp3\"\nsystems = [\"GPS\", \"Galileo\"]");
  EXPECT_TRUE(parseScene(tle, "ok.toml", ".").constellation.galileo);
  std::string no_gps = minimal();
  no_gps.replace(no_gps.find("source = \"yuma\""), 15, "source = \"sp3\"\nsystems = [\"Galileo\"]");
  EXPECT_NE(std::string(parseError(no_gps).what()).find("\"GPS\" is missing"), std::string::npos);
  std::string almanac = minimal();
  almanac.replace(almanac.find("source = \"yuma\""), 15, "source = \"yuma\"\nsystems = [\"GPS\", \"Galileo\"]");
  const InputError e = parseError(almanac);
  EXPECT_EQ(e.field(), "constellation.systems");
  EXPECT_NE(std::string(e.what()).find("almanac"), std::string::npos) << e.what();
}

// Oracle: the Walker T/P/F definition (Walker 1984): RAAN_p = RAAN_0 + 360 p / P and
// M = M_0 + 360 s / (T / P) + 360 F p / T; P must divide T and F lie in [0, P).
TEST(SceneSchema, WalkerConstellationsExpandIntoKeplerianSatellites) {
  std::string text = minimal();
  text += "\n[[lnss_walker]]\nname = \"W\"\nsatellites = 6\nplanes = 3\nphasing = 1\naltitude_km = 3000.0\n"
          "eccentricity = 0.0\ninclination_deg = 75.0\narg_periapsis_deg = 0.0\nraan_deg = 10.0\nmean_anomaly_deg = 5.0\n";
  const SceneSettings s = parseScene(text, "w.toml", ".");
  std::vector<const LnssSatellite*> w;
  for (const LnssSatellite& o : s.lnss)
    if (o.name.rfind("W-", 0) == 0) w.push_back(&o);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_EQ(w[3]->name, "W-2-2");
  const auto& k = std::get<KeplerianOrbit>(w[3]->orbit);  // plane 2 (p = 1), slot 2 (s = 1)
  EXPECT_NEAR(k.raan_rad / lnss::units::kDegree, 10.0 + 120.0, 1e-12);
  EXPECT_NEAR(k.mean_anomaly_rad / lnss::units::kDegree, 5.0 + 180.0 + 60.0, 1e-12);
  std::string bad = text;
  bad.replace(bad.find("planes = 3"), 10, "planes = 4");
  const InputError e = parseError(bad);
  EXPECT_NE(std::string(e.what()).find("planes"), std::string::npos) << e.what();
}

// Oracle: the family's definition (the Cartesian product of the swept arrays, the last key
// fastest, names NAME_<key><value>): 2 x 3 orbits with the elements they name.
TEST(SceneSchema, OrbitFamiliesExpandIntoTheProductOfTheSweptElements) {
  std::string text = minimal();
  text += "\n[[lnss_family]]\nname = \"F\"\nsemi_major_axis_km = 9750.5\neccentricity = [0.6, 0.7]\n"
          "inclination_deg = [50.0, 57.0, 63.5]\narg_periapsis_deg = 90.0\nraan_deg = 0.0\nmean_anomaly_deg = 0.0\n";
  const SceneSettings s = parseScene(text, "f.toml", ".");
  std::vector<const LnssSatellite*> f;
  for (const LnssSatellite& o : s.lnss)
    if (o.name.rfind("F_", 0) == 0) f.push_back(&o);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_EQ(f[0]->name, "F_e0.6_i50");
  EXPECT_EQ(f[4]->name, "F_e0.7_i57");
  const auto& k = std::get<KeplerianOrbit>(f[4]->orbit);
  EXPECT_NEAR(k.eccentricity, 0.7, 1e-15);
  EXPECT_NEAR(k.inclination_rad / lnss::units::kDegree, 57.0, 1e-12);
  EXPECT_NEAR(k.semi_major_axis_m, 9750.5e3, 1e-6);
  std::string empty = text;
  empty.replace(empty.find("[0.6, 0.7]"), 10, "[]");
  EXPECT_NE(std::string(parseError(empty).what()).find("eccentricity"), std::string::npos);
  std::string many = minimal() + "\n[[lnss_family]]\nname = \"G\"\nsemi_major_axis_km = 9750.5\neccentricity = [";
  for (int i = 0; i < 40; ++i) many += (i ? ", " : "") + std::to_string(0.01 * i);
  many += "]\ninclination_deg = [";
  for (int i = 0; i < 30; ++i) many += (i ? ", " : "") + std::to_string(40.0 + i);
  many += "]\narg_periapsis_deg = 90.0\nraan_deg = 0.0\nmean_anomaly_deg = 0.0\n";
  const InputError e = parseError(many);  // 1200 orbits
  EXPECT_NE(std::string(e.what()).find("at most 1000"), std::string::npos) << e.what();
}
