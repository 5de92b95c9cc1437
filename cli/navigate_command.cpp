// `lnss navigate`: orbit determination of one LNSS satellite from the GNSS signals its
// visibility timeline tracks (docs/guide.md, "lnss navigate").
#include <iostream>
#include <optional>

#include "lnss/core/error.hpp"
#include "lnss/pipeline/navigate.hpp"
#include "lnss/scene/scene.hpp"
#include "lnss/timing/clock.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {

// The named error model as the navigation filter sees it (navigation::navigationErrorModel).
timing::ErrorModel navigationErrors(const std::string& name) {
  try {
    return navigation::navigationErrorModel(timing::ErrorModel::named(name));
  } catch (const UsageError& u) {
    throw UsageError(std::string("--error-model: ") + u.what());
  }
}

class NavigateCommand final : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "navigate",
        "Orbit determination of one LNSS satellite from Earth-GNSS: an extended Kalman filter of position, "
        "velocity, clock bias and drift on a lower-fidelity force model than the truth, fed by the pseudoranges "
        "and range rates of every tracked signal. Writes DIR/summary.json and DIR/timeseries.csv.");
    c->add_option("--scene", scene_, "scene file (TOML)")->required();
    c->add_option("--out", out_, "output folder (created; files written atomically)")->required();
    c->add_option("--satellite", satellite_, "the LNSS satellite (default: the scene's only one)");
    c->add_option("--runs", runs_, "Monte Carlo runs (seeds seed .. seed + runs - 1; default 1)")->check(CLI::Range(1, 100000));
    c->add_option("--seed", seed_, "seed of the first run (default 1)");
    c->add_option("--clock", clock_, "the LNSS clock: CSAC (default), MAC, PRS-10, RAFS, DSAC");
    c->add_option("--m", m_, "measurement update every m steps (default 1)")->check(CLI::PositiveNumber);
    c->add_option("--true-clock", truth_, "the simulated clock: stochastic (default: what the filter's Q describes) or paper")
        ->check(CLI::IsMember({"paper", "stochastic"}));
    c->add_option("--gravity-degree", degree_, "the filter's lunar field, degree = order (default 8)")->check(CLI::Range(2, 200));
    c->add_option("--q-accel", q_accel_, "the filter's unmodelled-acceleration density [m^2/s^3] (default: measured along the orbit)");
    c->add_option("--error-model", error_model_,
                  "simulated errors: paper (white), gps (default: correlated broadcast errors and the GGTO residual, "
                  "considered), relativity-ignored and realistic are the same here (the LNSS ephemeris is estimated)");
    c->add_option("--settle-s", settle_s_, "the convergence left out of the RMS figures [s] (default 86400; shorter than the span)")->check(CLI::NonNegativeNumber);
    c->add_option("--duration-days", duration_days_, "span [days] (default: the scene's)")->check(CLI::PositiveNumber);
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    c->add_flag("--solution-oem", solution_oem_,
                "also write the first run's solution as CCSDS OEM with its covariance (DIR/solution.oem, or .xml)");
    c->add_option("--covariance-step-s", covariance_step_s_, "a covariance matrix in the solution OEM every this often [s] (default 3600)")
        ->check(CLI::PositiveNumber);
    c->add_option("--oem-version", oem_version_, "the solution OEM's CCSDS_OEM_VERS: 2 (default) or 3")->check(CLI::IsMember({"2", "3"}));
    c->add_option("--oem-format", oem_format_, "the solution OEM's form: kvn (default) or xml")->check(CLI::IsMember({"kvn", "xml"}));
    return c;
  }

  int run() override {
    scene::SceneSettings s = scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()});
    if (duration_days_ > 0) s.scenario.duration = Duration::days(duration_days_);
    const std::string name = chooseLnss(s, satellite_, scene_);
    pipeline::NavigateSettings ns;
    ns.runs = runs_;
    ns.seed = seed_;
    ns.gravity_degree = degree_;
    if (q_accel_ >= 0.0) ns.q_accel_m2ps3 = q_accel_;
    ns.nav.clock = timing::builtinClock(clock_);
    ns.nav.m = m_;
    ns.nav.truth = truth_ == "paper" ? timing::TruthModel::Paper : timing::TruthModel::Stochastic;
    ns.nav.settle_s = settle_s_;
    ns.nav.measurement.errors = navigationErrors(error_model_);
    ns.validate();  // before the (seconds-long) environment and propagation
    const pipeline::Environment env(s);
    const pipeline::RunSpan span = pipeline::RunSpan::of(s);
    const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
    const pipeline::SharedGeometry geo = pipeline::prepareGeometry(env, bodies, pipeline::OcclusionEngine::Embree, span);
    const orbit::Trajectory traj = pipeline::propagateOver(env.lnss(name), s, span);
    pipeline::ObserveSettings os;
    os.rows = visibility::TimelineRows::Trackable;
    const pipeline::Observation obs = pipeline::observe(env, geo, name, traj, span, os);
    const pipeline::Navigation nav = pipeline::navigate(env, geo, obs, traj, span, ns);
    std::optional<pipeline::SolutionOutput> solution;
    if (solution_oem_)
      solution = pipeline::SolutionOutput{covariance_step_s_,
                                          {oem_version_ + ".0", oem_format_ == "xml" ? orbit::OemFormat::Xml : orbit::OemFormat::Kvn},
                                          nowUtc()};
    const nlohmann::json j = pipeline::writeNavigation(nav, out_, {{"provenance", env.provenance()}}, solution);
    nlohmann::json out = {{"out", out_}};
    for (const char* k : {"satellite", "rms_position_m", "rms_velocity_mps", "rms_clock_bias_us", "rms_along_earth_m",
                          "rms_across_earth_m", "mean_nees", "runs", "seconds_per_run", "lunar_uere_m"})
      out[k] = j[k];
    std::cout << out.dump(2) << "\n";
    return 0;
  }

 private:
  std::string scene_, out_, satellite_, clock_ = "CSAC", truth_ = "stochastic", error_model_ = "gps";
  std::vector<std::string> data_dirs_;
  int runs_ = 1, m_ = 1, degree_ = 8;
  std::uint64_t seed_ = 1;
  double q_accel_ = -1.0, settle_s_ = 86400.0, duration_days_ = 0.0, covariance_step_s_ = 3600.0;
  bool solution_oem_ = false;
  std::string oem_version_ = "2", oem_format_ = "kvn";
};

}  // namespace

std::unique_ptr<Subcommand> makeNavigateCommand() { return std::make_unique<NavigateCommand>(); }

}  // namespace lnss::cli
