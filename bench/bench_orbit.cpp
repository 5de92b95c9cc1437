// Speed (and, with --altitude-study / --accuracy-study, fidelity) of the lunar force model and
// the propagators (RKF7(8), ABM) on the paper's orbits, read from scenes/paper.toml (nothing
// hard-coded).
//
//   build/bin/bench_orbit                         Google Benchmark timings
//   build/bin/bench_orbit --benchmark_format=json  the same as JSON
//   build/bin/bench_orbit --altitude-study [8,20,50,80]   min/max altitude over 61 days per degree
//   build/bin/bench_orbit --accuracy-study [wide] [ELFO|LLO|PCO]   max |dr| vs a tight RKF7(8)
//                                                 reference, 61 days, per integrator setting
//
// Degree 80 needs ../shared/reference/gravity/GL0660B_deg80.grv (not shipped); without it
// those rows are skipped. Figures are quoted in tests/orbit/propagation/README.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "lnss/core/constants.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/core/error.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/lunar_force_model.hpp"
#include "lnss/orbit/propagator.hpp"
#include "lnss/scene/scene.hpp"

using namespace lnss;
using namespace lnss::orbit;

namespace {

const Duration kSpan = Duration::days(61);
// Output spacing: integrate_times lands a step on every output epoch, so the grid caps the
// step. 600 s (= max_step_s) leaves RKF7(8) its natural steps; a 60 s grid costs 87842 steps
// whatever the orbit (measured: 1.14e6 evaluations). Finer grids: interpolate (trajectory.hpp).
const Duration kOutputStep = Duration::seconds(600);

scene::SceneSettings paperScene() { return scene::loadScene(std::string(LNSS_SOURCE_DIR) + "/scenes/paper.toml"); }

const pipeline::Environment& paperContext() {
  static const pipeline::Environment ctx(paperScene());
  return ctx;
}

// The paper scene flown with [propagation] integrator = "rkf78" (the default before the ABM).
const pipeline::Environment& paperContextRkf78() {
  static const pipeline::Environment ctx([] {
    scene::SceneSettings s = paperScene();
    s.propagation.integrator = scene::PropagationChoice::Integrator::Rkf78;
    return s;
  }());
  return ctx;
}

std::filesystem::path grv80() {
  return std::filesystem::path(LNSS_SOURCE_DIR) / ".." / "shared" / "reference" / "gravity" / "GL0660B_deg80.grv";
}

// The field for a degree: the built-in one up to its degree, the reference .grv above.
std::optional<GravityField> fieldFor(int degree) {
  if (degree <= kDefaultGravityDegree) return defaultLunarGravity();
  if (!std::filesystem::exists(grv80())) return std::nullopt;
  return readGrvFile(grv80(), kGl0660bGm_m3ps2, kLunarGravityRadius_m);
}

// The paper's Keplerian orbits (ELFO, LLO, PCO) as the scene gives them.
const scene::KeplerianOrbit& orbit(const char* name) {
  const scene::LnssSatellite* o = paperContext().scene().findLnss(name);
  if (!o || !std::holds_alternative<scene::KeplerianOrbit>(o->orbit))
    throw InputError("scenes/paper.toml", 0, "lnss", std::string("a Keplerian orbit named ") + name);
  return std::get<scene::KeplerianOrbit>(o->orbit);
}

// Initial MoonInertial state of a scene orbit, exactly as the product computes it.
PosVel initialState(const scene::KeplerianOrbit& o) { return pipeline::keplerianToMoonInertial(o, paperContext().frames()); }

std::unique_ptr<LunarForceModel> model(const scene::KeplerianOrbit& o, int degree, GravityField field) {
  ForceModelSettings fs;
  fs.degree = fs.order = degree;
  return std::make_unique<LunarForceModel>(fs, std::move(field), paperContext().ephemeris(), o.epoch, o.epoch + kSpan);
}

const char* kOrbits[] = {"ELFO", "LLO", "PCO"};

// range(1): 0 = RKF7(8) at its default tolerances (the default before the ABM), 1 = the
// default PropagatorSettings (Auto: the ABM for all three orbits).
PropagatorSettings settingsFor(std::int64_t which) {
  PropagatorSettings s;
  if (which == 0) s.integrator = Integrator::Rkf78;
  return s;
}

void BM_Propagate61Days(benchmark::State& st) {
  const scene::KeplerianOrbit& o = orbit(kOrbits[st.range(0)]);
  const auto f = model(o, kDefaultGravityDegree, defaultLunarGravity());
  const NumericalPropagator prop(*f, settingsFor(st.range(1)));
  const PosVel x0 = initialState(o);
  PropagationStatistics stats;
  for (auto _ : st) {
    const PropagationResult r = prop.propagate(x0, kSpan, kOutputStep);
    stats = r.stats;
    benchmark::DoNotOptimize(r.samples.back().pv.position_m.x());
  }
  st.SetLabel(std::string(kOrbits[st.range(0)]) + " deg " + std::to_string(kDefaultGravityDegree) + " " +
              integratorName(stats.integrator));
  st.counters["steps"] = static_cast<double>(stats.accepted_steps);
  st.counters["f_evals"] = static_cast<double>(stats.function_evaluations);
  st.counters["h_s"] = stats.fixed_step_s;
}
BENCHMARK(BM_Propagate61Days)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(2);

// What `lnss orbit` and the study do: the 61-day trajectory of each paper orbit at the scene's
// default force model, sampled every 60 s (integrated to 300 s nodes, quintic Hermite in
// between); the NRHO includes its design (CR3BP continuation + multiple shooting).
// range(1): 0 = the scene with integrator = "rkf78", 1 = the scene as it is (auto).
const char* kAllOrbits[] = {"ELFO", "NRHO", "LLO", "PCO"};
void BM_LnssTrajectory61Days(benchmark::State& st) {
  const pipeline::Environment& ctx = st.range(1) == 0 ? paperContextRkf78() : paperContext();
  const pipeline::LnssOrbit& o = ctx.lnss(kAllOrbits[st.range(0)]);
  const Epoch t0 = ctx.scene().scenario.start;
  for (auto _ : st) {
    const auto traj = o.propagate(t0, t0 + kSpan, Duration::seconds(60));
    benchmark::DoNotOptimize(traj.nodes().back().pv.position_m.x());
  }
  st.SetLabel(std::string(kAllOrbits[st.range(0)]) + ": " + o.model());
}
BENCHMARK(BM_LnssTrajectory61Days)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_ForceModelConstruction61Days(benchmark::State& st) {
  const scene::KeplerianOrbit& o = orbit("LLO");
  for (auto _ : st) benchmark::DoNotOptimize(model(o, kDefaultGravityDegree, defaultLunarGravity()));
}
BENCHMARK(BM_ForceModelConstruction61Days)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Acceleration(benchmark::State& st) {
  const int degree = static_cast<int>(st.range(0));
  std::optional<GravityField> field = fieldFor(degree);
  if (!field) {
    st.SkipWithError("GL0660B_deg80.grv not present");
    return;
  }
  const scene::KeplerianOrbit& o = orbit("LLO");
  const auto f = model(o, degree, *field);
  const PosVel x0 = initialState(o);
  double dt = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f->acceleration(dt, x0.position_m, x0.velocity_mps));
    dt += 1.0;
  }
}
BENCHMARK(BM_Acceleration)->Arg(8)->Arg(20)->Arg(50)->Arg(80);

int altitudeStudy(const std::vector<int>& degrees) {
  std::printf("orbit degree   min_alt_km  max_alt_km  steps  f_evals   wall_s  note\n");
  for (const char* name : kOrbits) {
    const scene::KeplerianOrbit& o = orbit(name);
    const PosVel x0 = initialState(o);
    for (int degree : degrees) {
      std::optional<GravityField> field = fieldFor(degree);
      if (!field) {
        std::printf("%-5s %6d   (GL0660B_deg80.grv absent)\n", name, degree);
        continue;
      }
      const auto f = model(o, degree, *field);
      const NumericalPropagator prop(*f, settingsFor(0));  // the RKF7(8) figures of README.md
      const auto t_start = std::chrono::steady_clock::now();
      double lo = 1e30, hi = 0;
      std::string note;
      PropagationStatistics stats;
      try {
        const PropagationResult r = prop.propagate(x0, kSpan, kOutputStep);
        stats = r.stats;
        for (const StateVector& s : r.samples) {
          const double h = s.pv.position_m.norm() - constants::kMoonMeanRadius_m;
          lo = std::min(lo, h);
          hi = std::max(hi, h);
        }
      } catch (const NumericalError& e) {
        note = e.what();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      std::printf("%-5s %6d %12.1f %11.1f %6lld %8lld %8.2f  %s\n", name, degree, lo / 1e3, hi / 1e3,
                  static_cast<long long>(stats.accepted_steps),
                  static_cast<long long>(stats.function_evaluations), wall, note.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

// Accuracy of the integrators against an independent tight reference, full default model,
// 61 days, on the product's 300 s node grid (lnss_orbit.cpp): RKF7(8) at abs 1e-10 m, rel 1e-15
// with steps capped at 30 s. Its convergence shows in two rows: RKF7(8) at 1e-8 / 1e-14
// uncapped (the reference the issue asked for) and the ABM 12 PECE at 10 s (another method).
// Columns: max |dr| over the nodes vs the reference, steps, evaluations, wall time.
struct StudyCase {
  std::string label;
  PropagatorSettings settings;
};

std::vector<StudyCase> accuracyCases(bool wide) {
  std::vector<StudyCase> c;
  auto rkf = [&](double abs_tol, double rel_tol) {
    PropagatorSettings s;
    s.integrator = Integrator::Rkf78;
    s.abs_tol_m = abs_tol;
    s.rel_tol = rel_tol;
    char b[64];
    std::snprintf(b, sizeof b, "rkf78 %.0e/%.0e", abs_tol, rel_tol);
    c.push_back({b, s});
  };
  auto abm = [&](int order, double step_s, bool pece) {
    PropagatorSettings s;
    s.integrator = Integrator::Abm;
    s.abm_order = order;
    s.abm_step_s = step_s;
    s.abm_pece = pece;
    char b[64];
    std::snprintf(b, sizeof b, "abm%d %s h<=%g s", order, pece ? "PECE" : "PEC", step_s);
    c.push_back({b, s});
  };
  rkf(1e-8, 1e-14);
  rkf(1e-9, 1e-15);
  abm(12, 10.0, true);
  rkf(1e-5, 1e-12);  // the RKF7(8) default
  rkf(1e-6, 1e-13);
  rkf(1e-7, 1e-13);
  c.push_back({"default (auto)", PropagatorSettings{}});
  PropagatorSettings abm_rule;
  abm_rule.integrator = Integrator::Abm;
  c.push_back({"abm, default step", abm_rule});
  const std::vector<double> steps = wide ? std::vector<double>{300, 150, 100, 75, 60, 50, 40, 30, 25, 20, 15}
                                         : std::vector<double>{100, 60, 30, 20, 15};
  for (bool pece : {false, true})
    for (int q : wide ? std::vector<int>{8, 10, 12} : std::vector<int>{10})
      for (double h : steps) abm(q, h, pece);
  return c;
}

int accuracyStudy(bool wide, const std::string& only) {
  const Duration node_step = Duration::seconds(300);
  std::printf("orbit case                 max_dr_m     steps   f_evals  wall_s  note\n");
  for (const char* name : kOrbits) {
    if (!only.empty() && only != name) continue;
    const scene::KeplerianOrbit& o = orbit(name);
    const PosVel x0 = initialState(o);
    const auto f = model(o, kDefaultGravityDegree, defaultLunarGravity());
    PropagatorSettings ref_settings;
    ref_settings.integrator = Integrator::Rkf78;
    ref_settings.abs_tol_m = 1e-10;
    ref_settings.rel_tol = 1e-15;
    ref_settings.max_step_s = 30.0;
    const auto t_ref = std::chrono::steady_clock::now();
    const PropagationResult ref = NumericalPropagator(*f, ref_settings).propagate(x0, kSpan, node_step);
    std::printf("%-5s %-20s %10s %9lld %9lld %7.2f  reference\n", name, "rkf78 1e-10/1e-15 30s", "0",
                static_cast<long long>(ref.stats.accepted_steps), static_cast<long long>(ref.stats.function_evaluations),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t_ref).count());
    std::fflush(stdout);
    for (const StudyCase& c : accuracyCases(wide)) {
      const auto t_start = std::chrono::steady_clock::now();
      std::string note;
      double dr = 0;
      PropagationStatistics stats;
      try {
        const PropagationResult r = NumericalPropagator(*f, c.settings).propagate(x0, kSpan, node_step);
        stats = r.stats;
        for (std::size_t k = 0; k < r.samples.size() && k < ref.samples.size(); ++k)
          dr = std::max(dr, (r.samples[k].pv.position_m - ref.samples[k].pv.position_m).norm());
        if (r.samples.size() != ref.samples.size()) note = "sample count differs";
        char b[64];
        std::snprintf(b, sizeof b, "%s h = %.2f s", integratorName(stats.integrator), stats.fixed_step_s);
        note += b;
      } catch (const Error& e) {
        note = e.what();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      std::printf("%-5s %-20s %10.3e %9lld %9lld %7.2f  %s\n", name, c.label.c_str(), dr,
                  static_cast<long long>(stats.accepted_steps), static_cast<long long>(stats.function_evaluations), wall,
                  note.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--altitude-study") == 0) {
      std::vector<int> degrees;  // optional comma-separated list after the flag
      if (i + 1 < argc) {
        for (const char* p = argv[i + 1]; *p;) {
          char* end = nullptr;
          const long d = std::strtol(p, &end, 10);
          if (end == p) break;
          degrees.push_back(static_cast<int>(d));
          p = *end == ',' ? end + 1 : end;
        }
      }
      if (degrees.empty()) degrees = {8, 20, 50, 80};
      return altitudeStudy(degrees);
    }
  }
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--accuracy-study") == 0) {
      bool wide = false;
      std::string only;
      for (int j = i + 1; j < argc; ++j) {
        if (std::strcmp(argv[j], "wide") == 0) wide = true;
        else only = argv[j];
      }
      return accuracyStudy(wide, only);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
