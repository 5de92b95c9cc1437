// Throughput of an orbit-family sweep (issue 20 item 6): `lnss study` over an [[lnss_family]]
// of 16 ELFO variants (eccentricity 0.5, 0.6, 0.7, 0.8 x inclination 50, 57, 63.5, 70 deg, the
// paper's ELFO semi-major axis and perilune argument), each orbit's geometry computed once, one
// timing case per orbit (CSAC, m = 5), no figures, 7 days at 60 s with two-body orbits and
// with the scene's numerical force model. Counter: orbits per minute on this machine.
//
//   build/bin/bench_sweep --benchmark_format=json --benchmark_out=sweep.json
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "lnss/scene/scene.hpp"
#include "lnss/study/study.hpp"

using namespace lnss;

namespace {

constexpr const char* kFamily = R"(schema_version = 1
[scenario]
name = "elfo-family"
start = "2025-11-09T00:00:00 UTC"
duration_days = 7.0
step_s = 60.0
[ephemeris]
backend = "swisseph"
swiss_ephemeris_dir = "/usr/share/libswe/ephe"
[constellation]
source = "tle"
file = "/usr/share/rtklib/TLE_20201201txt.txt"
satellite_catalog = "/usr/share/rtklib/TLE_GNSS_SATNO.txt"
expected_count = 31
[propagation]
model = "MODEL"
[[lnss_family]]
name = "ELFO"
frame = "MoonME"
semi_major_axis_km = 9750.5
eccentricity = [0.5, 0.6, 0.7, 0.8]
inclination_deg = [50.0, 57.0, 63.5, 70.0]
arg_periapsis_deg = 90.0
raan_deg = 0.0
mean_anomaly_deg = 0.0
)";

void BM_FamilySweep7d(benchmark::State& st) {
  std::string text = kFamily;
  text.replace(text.find("MODEL"), 5, st.range(0) == 0 ? "two-body" : "numerical");
  // A scene file (its SHA-256 goes into the provenance), written once per variant.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / ("lnss_bench_sweep_" + std::to_string(st.range(0)) + ".toml");
  std::ofstream(file) << text;
  const scene::SceneSettings scene = scene::loadScene(file, {std::string(LNSS_SOURCE_DIR) + "/scenes"});
  study::StudySettings ss;
  ss.out = std::filesystem::temp_directory_path() / "lnss_bench_sweep";
  ss.clocks = {"CSAC"};
  ss.m = {5};
  ss.plots = false;
  ss.reconcile = false;
  std::size_t orbits = 0;
  for (auto _ : st) {
    std::filesystem::remove_all(ss.out);
    study::StudyRunner runner(scene, ss);
    const auto names = runner.orbitNames();
    orbits = names.size();
    benchmark::DoNotOptimize(runner.finish(runner.runOrbits(names)));
  }
  st.SetLabel(st.range(0) == 0 ? "two-body" : "numerical");
  st.counters["orbits"] = static_cast<double>(orbits);
  st.counters["orbits_per_min"] =
      benchmark::Counter(60.0 * static_cast<double>(orbits) * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(ss.out);
}
BENCHMARK(BM_FamilySweep7d)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
