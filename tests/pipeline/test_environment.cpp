// The pipeline's seams: the Environment built from a scene (no meshes, every file read at
// construction), the LNSS orbit factory per kind, satellite names as users type them, and the
// estimate record shared by `lnss filter` and the study.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/pipeline/estimate.hpp"
#include "lnss/pipeline/observe.hpp"

using namespace lnss;
namespace fs = std::filesystem;

namespace {

const fs::path kScenes = fs::path(LNSS_SOURCE_DIR) / "scenes";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The LLO scene with its [[lnss]] table replaced by `lnss` and [shapes] by `shapes`, flown
// two-body (fast: these tests are about the seams, not the force model).
scene::SceneSettings lloWith(const std::string& lnss, const std::string& shapes = "") {
  std::string text = slurp(kScenes / "llo.toml");
  text = text.substr(0, text.find("[[lnss]]")) + lnss;
  if (!shapes.empty()) {
    const auto a = text.find("[shapes]"), b = text.find("[receiver]");
    text = text.substr(0, a) + shapes + text.substr(b);
  }
  scene::SceneSettings s = scene::parseScene(text, "test.toml", kScenes);
  s.propagation.model = scene::PropagationChoice::Model::TwoBody;
  return s;
}

}  // namespace

// Oracle: Kepler's third law, T = 2 pi sqrt(a^3 / GM), for the paper's ELFO (a = 9750.5 km): the
// elements -> state -> energy -> period chain must return the scene's semi-major axis (1e-9
// relative: the vis-viva round trip in double).
TEST(Environment, OrbitsAreBuiltPerKindWithTheirModelAndPeriod) {
  const pipeline::Environment env(scene::loadScene(kScenes / "paper.toml"));
  const double a_m = 9750.5e3;
  const double want_s = 2.0 * std::numbers::pi * std::sqrt(a_m * a_m * a_m / constants::kMoonGm_m3ps2);
  EXPECT_NEAR(env.lnss("ELFO").nominalPeriod().toSeconds(), want_s, 1e-9 * want_s);
  // [propagation] integrator = "auto": RKF7(8) for the ELFO (e = 0.7 > 0.5), the ABM for the LLO.
  EXPECT_EQ(env.lnss("ELFO").model().rfind("RKF7(8) (Boost.Odeint)", 0), 0u) << env.lnss("ELFO").model();
  EXPECT_NE(env.lnss("LLO").model().find("h <= 20.1 s"), std::string::npos) << env.lnss("LLO").model();
  // The NRHO's period is the CR3BP halo's with the scene's 4500 km perilune: 6.99 d (the L2
  // southern family near the 9:2 synodic resonance of the paper, which quotes ~7 d).
  EXPECT_NEAR(env.lnss("NRHO").nominalPeriod().toSeconds() / 86400.0, 6.993, 0.005);
  EXPECT_NE(env.lnss("NRHO").model().find("NRHO"), std::string::npos);
  EXPECT_THROW((void)env.lnss("elfo"), InputError) << "Environment::lnss takes exact names; resolveLnss maps user input";
  // Provenance names every orbit's model.
  EXPECT_EQ(env.provenance()["lnss_orbit_models"].size(), 4u);
}

// The scene's [propagation] integrator and tolerances reach the propagator settings.
TEST(Environment, PropagationChoiceMapsOntoThePropagatorSettings) {
  scene::PropagationChoice c;
  c.integrator = scene::PropagationChoice::Integrator::Rkf78;
  c.abs_tol_m = 1e-7;
  c.rel_tol = 1e-13;
  c.abm_step_s = 12.5;
  const orbit::PropagatorSettings ps = pipeline::propagatorSettings(c);
  EXPECT_EQ(ps.integrator, orbit::Integrator::Rkf78);
  EXPECT_EQ(ps.abs_tol_m, 1e-7);
  EXPECT_EQ(ps.rel_tol, 1e-13);
  EXPECT_EQ(ps.abm_step_s, 12.5);
  c.integrator = scene::PropagationChoice::Integrator::Abm;
  EXPECT_EQ(pipeline::propagatorSettings(c).integrator, orbit::Integrator::Abm);
  EXPECT_EQ(pipeline::propagatorSettings(scene::PropagationChoice{}).integrator, orbit::Integrator::Auto);
  scene::SceneSettings s = scene::loadScene(kScenes / "paper.toml");
  s.propagation.integrator = scene::PropagationChoice::Integrator::Rkf78;
  const pipeline::Environment env(std::move(s));
  EXPECT_EQ(env.lnss("LLO").model().rfind("RKF7(8) (Boost.Odeint) with lunar gravity", 0), 0u) << env.lnss("LLO").model();
}

// Oracle: the closed-form two-body propagation (orbit::propagateTwoBody, checked against
// poliastro in tests/orbit): one state by propagateTo and the same epoch of a propagated
// trajectory are one computation, so they agree to rounding (1 mm at lunar orbit radii).
TEST(Environment, OneStateAndTheTrajectoryAgree) {
  const scene::SceneSettings s =
      lloWith(std::string("[[lnss]]\nname = \"K\"\norbit = \"keplerian\"\nframe = \"MoonME\"\naltitude_km = 100.0\n"
                         "eccentricity = 0.01\ninclination_deg = 28.5\nraan_deg = 0.0\narg_periapsis_deg = 0.0\n"
                         "mean_anomaly_deg = 0.0\n"));
  const pipeline::Environment env(s);
  const Epoch t0 = s.scenario.start, t1 = t0 + Duration::hours(3.0);
  const orbit::Trajectory traj = env.lnss("K").propagate(t0, t1, Duration::seconds(60.0));
  const Epoch t = t0 + Duration::seconds(5400.0);
  EXPECT_LT((env.lnss("K").propagateTo(t).position_m - traj.state(t).position_m).norm(), 1e-3);
  EXPECT_EQ(env.lnss("K").model().rfind("two-body", 0), 0u);
}

// An OEM orbit is read when the Environment is built: a bad OBJECT_NAME fails there, naming the
// field, before any command computes anything.
TEST(Environment, AnOemOrbitIsReadAndCheckedAtConstruction) {
  const std::string oem = (fs::path(LNSS_TEST_DATA_DIR) / "oem" / "example_moon_elfo.oem").string();
  const scene::SceneSettings good = lloWith("[[lnss]]\nname = \"E\"\norbit = \"oem\"\nfile = \"" + oem +
                                            "\"\nobject_name = \"LNSS-ELFO-1\"\n");
  const pipeline::Environment env(good);
  EXPECT_NE(env.lnss("E").model().find("CCSDS OEM"), std::string::npos);
  bool listed = false;
  for (const pipeline::LoadedFile& f : env.loadedFiles()) listed |= f.role == "oem:E" && f.sha256.size() == 64;
  EXPECT_TRUE(listed) << "the OEM file is in the provenance with its SHA-256";
  const scene::SceneSettings bad = lloWith("[[lnss]]\nname = \"E\"\norbit = \"oem\"\nfile = \"" + oem +
                                           "\"\nobject_name = \"NOPE\"\n");
  try {
    const pipeline::Environment e(bad);
    ADD_FAILURE() << "an unknown OBJECT_NAME was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "lnss.object_name");
  }
}

// The meshes are not part of the Environment: a scene whose Moon DEM label is unreadable still
// gives states (what `lnss ephemeris` needs), and fails only when the shapes are built.
TEST(Environment, BodyMeshesAreBuiltOnlyWhenAsked) {
  const fs::path dir = fs::temp_directory_path() / "lnss_pipeline_lazy_shapes";
  fs::create_directories(dir);
  std::ofstream(dir / "broken.lbl") << "PDS_VERSION_ID = PDS3\nthis is not a DEM label\n";
  const scene::SceneSettings s =
      lloWith(std::string("[[lnss]]\nname = \"LLO\"\norbit = \"keplerian\"\naltitude_km = 100.0\neccentricity = 0.0\n"
                         "inclination_deg = 28.5\nraan_deg = 0.0\narg_periapsis_deg = 0.0\nmean_anomaly_deg = 0.0\n"),
              "[shapes]\nmoon = \"dem\"\nmoon_dem = \"" + (dir / "broken.lbl").string() + "\"\n");
  const pipeline::Environment env(s);
  const StateVector x = pipeline::computeState(env, "LLO", s.scenario.start, FrameId::MoonInertial);
  EXPECT_NEAR(x.pv.position_m.norm(), 1837.4e3, 1.0);
  EXPECT_THROW((void)pipeline::buildBodyShapes(s), InputError);
}

// Names as users type them (DESIGN.md CLI contract): any case, "LNSS" for the only one; GPS PRNs
// in either case give the provider's state.
TEST(Environment, SatelliteNamesAsUsersTypeThem) {
  const scene::SceneSettings s = scene::loadScene(kScenes / "llo.toml");
  scene::SceneSettings two_body = s;
  two_body.propagation.model = scene::PropagationChoice::Model::TwoBody;
  const pipeline::Environment env(two_body);
  const Epoch t = s.scenario.start + Duration::hours(1.0);
  const Eigen::Vector3d a = pipeline::computeState(env, "llo", t, FrameId::GCRF).pv.position_m;
  const Eigen::Vector3d b = pipeline::computeState(env, "LNSS", t, FrameId::GCRF).pv.position_m;
  EXPECT_EQ(a, b);
  EXPECT_EQ(pipeline::computeState(env, "g13", t, FrameId::GCRF).pv.position_m,
            pipeline::computeState(env, "G13", t, FrameId::GCRF).pv.position_m);
  try {
    (void)pipeline::computeState(env, "ELFO", t, FrameId::GCRF);
    ADD_FAILURE() << "an unknown satellite was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "satellite");
    EXPECT_NE(std::string(e.what()).find("LLO, G"), std::string::npos) << e.what();
  }
}

// The study plans its filter runs from the timeline in memory, `lnss filter` from the written
// schedule.csv: the two plans must be the same, value for value (the schedule's columns are
// quantized so that writing and reading back is exact: visibility::scheduleRow).
TEST(Stages, ThePlanFromTheTimelineEqualsThePlanFromTheWrittenSchedule) {
  scene::SceneSettings s = scene::loadScene(kScenes / "elfo.toml");
  s.scenario.duration = Duration::hours(6.0);
  s.propagation.model = scene::PropagationChoice::Model::TwoBody;
  const pipeline::Environment env(s);
  const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
  const pipeline::RunSpan span = pipeline::RunSpan::of(s);
  const pipeline::SharedGeometry geo = pipeline::prepareGeometry(env, bodies, pipeline::OcclusionEngine::Embree, span);
  const orbit::Trajectory traj = pipeline::propagateOver(env.lnss("ELFO"), s, span);
  const pipeline::Observation obs = pipeline::observe(env, geo, "ELFO", traj, span);
  const fs::path dir = fs::temp_directory_path() / ("lnss_pipeline_plan_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const nlohmann::json summary = pipeline::writeObservation(obs, dir, true);
  for (const char* key : {"visible_ge1_percent", "visible_ge4_percent", "max_ecop_s", "step_s", "duration_s", "gps_satellites"})
    EXPECT_TRUE(summary.contains(key)) << key << " (DESIGN.md contract of lnss visibility)";
  const timing::TrackingPlan a = pipeline::trackingPlanOf(obs.timeline);
  const pipeline::PlannedSchedule b = pipeline::readPlan(dir / "schedule.csv", 0.0, 60.0);
  EXPECT_EQ(b.span_source, (dir / "summary.json").string());
  ASSERT_EQ(a.n_steps, b.plan.n_steps);
  EXPECT_EQ(a.offsets, b.plan.offsets);
  EXPECT_EQ(a.cn0_dbhz, b.plan.cn0_dbhz);
  EXPECT_GT(a.cn0_dbhz.size(), 100u) << "the ELFO sees GPS over these 6 hours";

  // The estimate record: the contract keys, and for one run the Monte Carlo means are the run.
  pipeline::EstimateSettings es;
  es.filter.m = 5;
  const pipeline::Estimate e = pipeline::estimate(a, timing::builtinClock("CSAC"), es);
  const nlohmann::json j = e.toJson();
  for (const char* key : {"rms_bias_us", "rms_drift_ns_per_s", "lunar_uere_m", "clock", "m", "seed"})
    EXPECT_TRUE(j.contains(key)) << key << " (DESIGN.md contract of lnss filter)";
  EXPECT_EQ(j["rms_bias_us"].get<double>(), j["first_run"]["rms_bias_us"].get<double>());
  EXPECT_EQ(j["m"].get<int>(), 5);
  EXPECT_EQ(j["steps"].get<std::size_t>(), 360u);
}
