// Speed (and, with --altitude-study, fidelity) of the lunar force model and the RKF7(8)
// propagator on the paper's orbits, read from scenes/paper.toml (nothing hard-coded).
//
//   build/bin/bench_orbit                         Google Benchmark timings
//   build/bin/bench_orbit --altitude-study [8,20,50,80]   min/max altitude over 61 days per degree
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

const pipeline::Environment& paperContext() {
  static const pipeline::Environment ctx(scene::loadScene(std::string(LNSS_SOURCE_DIR) + "/scenes/paper.toml"));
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

void BM_Propagate61Days(benchmark::State& st) {
  const scene::KeplerianOrbit& o = orbit(kOrbits[st.range(0)]);
  const auto f = model(o, kDefaultGravityDegree, defaultLunarGravity());
  const NumericalPropagator prop(*f, PropagatorSettings{});
  const PosVel x0 = initialState(o);
  PropagationStatistics stats;
  for (auto _ : st) {
    const PropagationResult r = prop.propagate(x0, kSpan, kOutputStep);
    stats = r.stats;
    benchmark::DoNotOptimize(r.samples.back().pv.position_m.x());
  }
  st.SetLabel(std::string(kOrbits[st.range(0)]) + " deg " + std::to_string(kDefaultGravityDegree));
  st.counters["steps"] = static_cast<double>(stats.accepted_steps);
  st.counters["f_evals"] = static_cast<double>(stats.function_evaluations);
}
BENCHMARK(BM_Propagate61Days)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(2);

// What `lnss orbit` and the study do: the 61-day trajectory of each paper orbit at the scene's
// default force model, sampled every 60 s (integrated to 300 s nodes, quintic Hermite in
// between); the NRHO includes its design (CR3BP continuation + multiple shooting).
const char* kAllOrbits[] = {"ELFO", "NRHO", "LLO", "PCO"};
void BM_LnssTrajectory61Days(benchmark::State& st) {
  const pipeline::Environment& ctx = paperContext();
  const pipeline::LnssOrbit& o = ctx.lnss(kAllOrbits[st.range(0)]);
  const Epoch t0 = ctx.scene().scenario.start;
  for (auto _ : st) {
    const auto traj = o.propagate(t0, t0 + kSpan, Duration::seconds(60));
    benchmark::DoNotOptimize(traj.nodes().back().pv.position_m.x());
  }
  st.SetLabel(std::string(kAllOrbits[st.range(0)]) + ": " + o.model());
}
BENCHMARK(BM_LnssTrajectory61Days)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(2);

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
      const NumericalPropagator prop(*f, PropagatorSettings{});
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
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
