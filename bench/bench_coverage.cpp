// Speed of the coverage geometry: every site of scenes/south-pole.toml's south-polar grid (764
// sites, 20 km apart) against its 6 LNSS satellites every 60 s for 7 days (10 081 epochs), on the
// lunar sphere (arg 0) and on the LOLA LDEM_4 terrain (arg 1); and the issue-17 target as such
// (arg 2): the same scene with a 17.3 km grid (1 000 sites and more, with the 3 named) and 8 satellites
// (Walker ELFO 4/4/1, PCO 3/3/1 and the NRHO), terrain on, under 10 s. The propagation, the
// shared tables and the satellites' UERE runs are made once, outside the timing.
//
//   build/bin/bench_coverage --benchmark_format=json --benchmark_out=cov.json
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <memory>

#include "lnss/pipeline/coverage.hpp"
#include "lnss/scene/scene.hpp"

using namespace lnss;

namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("bench_coverage: '" + from + "' not in scenes/south-pole.toml");
  return text.replace(at, from.size(), to);
}

// range(0) >= 1: on the LOLA LDEM_4 terrain of ../shared/reference (skipped without it): the
// sites' surfaces and horizons (applyTerrain, sites x 72 azimuths) are in `terrain_s`.
void BM_SouthPoleGrid7d(benchmark::State& st) {
  const std::string dir = std::string(LNSS_SOURCE_DIR) + "/scenes";
  std::string text;
  {
    std::ifstream f(dir + "/south-pole.toml");
    text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  if (st.range(0) == 2) {
    text = replaced(text, "satellites = 3\nplanes = 3\n", "satellites = 4\nplanes = 4\n");
    text = replaced(text, "satellites = 2\nplanes = 2\n", "satellites = 3\nplanes = 3\n");
    text = replaced(text, "spacing_km = 20.0", "spacing_km = 17.3");
  }
  scene::SceneSettings sc = scene::parseScene(text, dir + "/south-pole.toml", dir);
  const bool terrain = st.range(0) >= 1;
  if (terrain) {
    const std::filesystem::path dem = std::string(LNSS_SOURCE_DIR) + "/../shared/reference/moon-dem/LDEM_4.LBL";
    if (!std::filesystem::exists(dem)) {
      st.SkipWithError("needs ../shared/reference/moon-dem/LDEM_4.LBL");
      return;
    }
    sc.shapes.moon = scene::ShapesChoice::Moon::Dem;
    sc.shapes.moon_dem = {dem};
  }
  const pipeline::Environment env(sc);
  const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(sc);
  const pipeline::RunSpan span = pipeline::RunSpan::of(sc);
  const pipeline::SharedGeometry geo = pipeline::prepareGeometry(env, bodies, pipeline::OcclusionEngine::Embree, span);
  std::vector<std::pair<std::string, orbit::Trajectory>> trajs;
  for (const auto& o : sc.lnss) trajs.emplace_back(o.name, pipeline::propagateOver(env.lnss(o.name), sc, span));
  const std::vector<double> uere(trajs.size(), 5.0);
  double seconds = 0, terrain_s = 0;
  std::size_t sites = 0, epochs = 0;
  for (auto _ : st) {
    const pipeline::CoverageResult c = pipeline::computeCoverage(env, geo, span, trajs, uere, terrain ? &bodies : nullptr);
    seconds += c.coverage_s;
    terrain_s += c.terrain_s;
    sites = c.sites.size();
    epochs = c.epochs;
  }
  st.counters["coverage_s"] = seconds / static_cast<double>(st.iterations());
  st.counters["terrain_s"] = terrain_s / static_cast<double>(st.iterations());
  st.counters["sites"] = static_cast<double>(sites);
  st.counters["satellites"] = static_cast<double>(trajs.size());
  st.counters["total_s"] = (seconds + terrain_s) / static_cast<double>(st.iterations());
  st.counters["site_epochs_per_s"] = static_cast<double>(sites * epochs) / (seconds / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_SouthPoleGrid7d)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
