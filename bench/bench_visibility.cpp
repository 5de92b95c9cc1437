// Speed of a full 61-day visibility timeline (31 GPS satellites, 60 s grid, event refinement of
// every interval edge, outputs written) for each paper orbit, by stage:
//   tables   GPS / Moon / Sun state tables and the Earth / Moon attitude tables
//   timeline lines of sight, link budgets and occlusion on the grid, then event refinement
//            and the metrics
//   outputs  schedule.csv, intervals.csv, timeline.csv, summary.json into a temporary folder
//   total    all three (what `lnss visibility` does after propagating the LNSS orbit)
// The LNSS propagation (bench_orbit) is done once, outside the timings. Counters: lines of
// sight per second (grid + refinement) and the share of each stage.
//
// BM_Roofline61d (issue 20): each stage's lines of sight per second against the analytic floor
// measured in the same run.
//
//   build/bin/bench_visibility --benchmark_format=json --benchmark_out=vis.json
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <vector>

#include "paper_orbits.hpp"

using namespace lnss;
using namespace lnss::visibility;

namespace {

using bench::kPaperOrbits;
using OrbitSetup = bench::PaperOrbit;
OrbitSetup& setup(int i) { return bench::paperOrbit(i); }

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void BM_Timeline61d(benchmark::State& st) {
  OrbitSetup& s = setup(static_cast<int>(st.range(0)));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lnss_bench_visibility";
  double tables = 0, timeline = 0, geometry = 0, events = 0, outputs = 0, study_outputs = 0, los = 0;
  std::filesystem::create_directories(dir / "study");
  for (auto _ : st) {
    auto t0 = std::chrono::steady_clock::now();
    const pipeline::SharedGeometry geo = pipeline::prepareGeometry(*s.env, *s.bodies, pipeline::OcclusionEngine::Embree, s.span);
    tables += since(t0);
    t0 = std::chrono::steady_clock::now();
    const pipeline::Observation obs = pipeline::observe(*s.env, geo, s.name, *s.traj, s.span);
    const Timeline& tl = obs.timeline;
    timeline += since(t0);
    geometry += tl.times.geometry_s;
    events += tl.times.events_s;
    t0 = std::chrono::steady_clock::now();
    pipeline::writeObservation(obs, dir, /*with_schedule=*/true);
    outputs += since(t0);
    // The files a study writes per orbit (no schedule.csv): issue 20's "timeline with events
    // and outputs" target is timeline_s + study_outputs_s.
    t0 = std::chrono::steady_clock::now();
    pipeline::writeObservation(obs, dir / "study", /*with_schedule=*/false);
    study_outputs += since(t0);
    los += static_cast<double>(tl.lines_of_sight);
  }
  const double n = static_cast<double>(st.iterations()), total = tables + timeline + outputs;
  st.SetLabel(kPaperOrbits[st.range(0)]);
  st.counters["tables_s"] = tables / n;
  st.counters["timeline_s"] = timeline / n;
  st.counters["outputs_s"] = outputs / n;
  st.counters["study_outputs_s"] = study_outputs / n;
  st.counters["timeline_with_study_outputs_s"] = (timeline + study_outputs) / n;
  st.counters["total_s"] = total / n;
  st.counters["geometry_link_share"] = geometry / total;
  st.counters["events_share"] = events / total;
  st.counters["tables_share"] = tables / total;
  st.counters["outputs_share"] = outputs / total;
  st.counters["los_per_s"] = los / timeline;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Timeline61d)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

// The floor: the same lines of sight as the orbit's grid (epochs x satellites), each tested
// against an analytic Earth and Moon (two spheres: the segment's closest approach to each centre
// against its radius), laid out as the problem is: per epoch one LNSS position and the
// satellites' positions (structure of arrays, single precision: 4 SSE2 lanes, the portable
// baseline of this build), the per-epoch count of blocked lines kept; over all the threads TBB
// has (the same as the timeline's). Synthetic positions (LNSS near the Moon, GPS on a 26 600 km
// shell about an Earth 384 400 km away): the analytic test costs the same whatever the geometry,
// so this is the rate no visibility stage can beat on this machine.
double analyticFloorLosPerS(std::size_t epochs, std::size_t sats) {
  std::vector<float> lx(epochs), ly(epochs), lz(epochs), gx(epochs * sats), gy(epochs * sats), gz(epochs * sats);
  std::vector<int> blocked(epochs);
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  auto u = [&] {  // splitmix64 in [-1, 1)
    x += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<float>(static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0);
  };
  // Positions in units of 1000 km (float keeps 7 digits: metres at the Earth, 0.1 km at the Moon).
  for (std::size_t e = 0; e < epochs; ++e) {
    lx[e] = 384.4f + 3.0f * u(); ly[e] = 3.0f * u(); lz[e] = 3.0f * u();
    for (std::size_t k = 0; k < sats; ++k) {
      gx[e * sats + k] = 26.6f * u(); gy[e * sats + k] = 26.6f * u(); gz[e * sats + k] = 26.6f * u();
    }
  }
  const float re2 = 6.378137f * 6.378137f, rm2 = 1.7374f * 1.7374f, mx = 384.4f;
  auto kernel = [&](std::size_t lo, std::size_t hi) {
    for (std::size_t e = lo; e < hi; ++e) {
      const float ax = lx[e], ay = ly[e], az = lz[e], amx = ax - mx;
      const float* __restrict bx = gx.data() + e * sats;
      const float* __restrict by = gy.data() + e * sats;
      const float* __restrict bz = gz.data() + e * sats;
      int count = 0;
      for (std::size_t k = 0; k < sats; ++k) {
        const float dx = bx[k] - ax, dy = by[k] - ay, dz = bz[k] - az;
        const float inv = 1.0f / (dx * dx + dy * dy + dz * dz);
        // Earth at the origin, Moon at (mx, 0, 0): t of closest approach clamped to [0, 1].
        const float te = std::min(1.0f, std::max(0.0f, -(ax * dx + ay * dy + az * dz) * inv));
        const float ex = ax + te * dx, ey = ay + te * dy, ez = az + te * dz;
        const float tm = std::min(1.0f, std::max(0.0f, -(amx * dx + ay * dy + az * dz) * inv));
        const float qx = amx + tm * dx, qy = ay + tm * dy, qz = az + tm * dz;
        count += (ex * ex + ey * ey + ez * ez < re2) | (qx * qx + qy * qy + qz * qz < rm2);
      }
      blocked[e] = count;
    }
  };
  double best = 0.0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, epochs, 1024), [&](const tbb::blocked_range<std::size_t>& r) { kernel(r.begin(), r.end()); });
    benchmark::DoNotOptimize(blocked.data());
    best = std::max(best, static_cast<double>(epochs * sats) / since(t0));
  }
  return best;
}

// The roofline: per stage, lines of sight per second against the analytic floor measured in
// the same run (same machine, same threads). grid_los = epochs x satellites; the geometry stage
// (lines, link budgets, occlusion on the grid) and the whole timeline (+ event refinement,
// metrics) and the timeline with its outputs, each as a rate and as a fraction of the floor.
void BM_Roofline61d(benchmark::State& st) {
  OrbitSetup& s = setup(static_cast<int>(st.range(0)));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lnss_bench_roofline";
  const pipeline::SharedGeometry geo = pipeline::prepareGeometry(*s.env, *s.bodies, pipeline::OcclusionEngine::Embree, s.span);
  double geometry = 0, timeline = 0, outputs = 0, grid = 0, all = 0, floor = 0;
  for (auto _ : st) {
    auto t0 = std::chrono::steady_clock::now();
    const pipeline::Observation obs = pipeline::observe(*s.env, geo, s.name, *s.traj, s.span);
    timeline += since(t0);
    geometry += obs.timeline.times.geometry_s;
    grid = static_cast<double>(obs.timeline.epochs) * static_cast<double>(obs.timeline.sats.size());
    all = static_cast<double>(obs.timeline.lines_of_sight);
    t0 = std::chrono::steady_clock::now();
    pipeline::writeObservation(obs, dir, /*with_schedule=*/true);
    outputs += since(t0);
    floor = std::max(floor, analyticFloorLosPerS(static_cast<std::size_t>(obs.timeline.epochs), obs.timeline.sats.size()));
  }
  const double n = static_cast<double>(st.iterations());
  st.SetLabel(kPaperOrbits[st.range(0)]);
  st.counters["threads"] = static_cast<double>(tbb::this_task_arena::max_concurrency());
  st.counters["grid_los"] = grid;
  st.counters["floor_los_per_s"] = floor;
  st.counters["geometry_los_per_s"] = grid / (geometry / n);
  st.counters["timeline_los_per_s"] = grid / (timeline / n);
  st.counters["with_outputs_los_per_s"] = grid / ((timeline + outputs) / n);
  st.counters["geometry_of_floor"] = grid / (geometry / n) / floor;
  st.counters["timeline_of_floor"] = grid / (timeline / n) / floor;
  st.counters["with_outputs_of_floor"] = grid / ((timeline + outputs) / n) / floor;
  st.counters["refinement_los"] = all - grid;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Roofline61d)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

// Issue 20's 1 s grid: the four paper orbits over 61 days every second (5.27 M epochs x 31
// satellites each, ~650 M lines of sight in all) as `lnss visibility --step-s 1 --no-schedule`
// computes them (no rows; events, intervals, metrics), each orbit's tables built once outside
// the timing, with timeline.csv, intervals.csv and summary.json written. Counters: the whole
// four-orbit time, its lines of sight per second, and each orbit's visibility and output time.
void BM_Grid1s61dFourOrbits(benchmark::State& st) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lnss_bench_grid1s";
  std::vector<pipeline::SharedGeometry> geo;
  for (int i = 0; i < 4; ++i) {
    OrbitSetup& s = setup(i);
    geo.push_back(pipeline::prepareGeometry(*s.env, *s.bodies, pipeline::OcclusionEngine::Embree, s.span));
  }
  double total = 0, los = 0;
  std::vector<double> vis(4, 0.0), out(4, 0.0);
  for (auto _ : st) {
    for (int i = 0; i < 4; ++i) {
      OrbitSetup& s = setup(i);
      pipeline::RunSpan span = s.span;
      span.step = Duration::seconds(1);
      auto t0 = std::chrono::steady_clock::now();
      const pipeline::Observation obs =
          pipeline::observe(*s.env, geo[static_cast<std::size_t>(i)], s.name, *s.traj, span, {0.0, TimelineRows::None});
      vis[static_cast<std::size_t>(i)] += since(t0);
      const auto t1 = std::chrono::steady_clock::now();
      pipeline::writeObservation(obs, dir, /*with_schedule=*/false);
      out[static_cast<std::size_t>(i)] += since(t1);
      total += since(t0);
      los += static_cast<double>(obs.timeline.lines_of_sight);
    }
  }
  const double n = static_cast<double>(st.iterations());
  st.counters["total_s"] = total / n;
  st.counters["los"] = los / n;
  st.counters["los_per_s"] = los / total;
  for (int i = 0; i < 4; ++i) {
    st.counters[std::string(kPaperOrbits[i]) + "_visibility_s"] = vis[static_cast<std::size_t>(i)] / n;
    st.counters[std::string(kPaperOrbits[i]) + "_outputs_s"] = out[static_cast<std::size_t>(i)] / n;
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Grid1s61dFourOrbits)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
