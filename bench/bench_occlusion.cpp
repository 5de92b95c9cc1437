// Lines of sight per second for the three occlusion paths (analytic, Embree hybrid, Embree
// alone) at 1 and 2 threads, Moon icospheres of 20 480 / 327 680 / 1 310 720 triangles.
// Workload (time-ordered, realistic): 31 GPS-like satellites on circular 26 560 km orbits
// (6 planes at 55 deg) x N epochs (60 s step), one LNSS target on a 5 000 km-radius orbit
// around a Moon at 384 400 km moving on its orbit; Earth rotating (ERA rate), Moon librating.
// All epochs go in one batch (occludedPosed), segments ordered by epoch.
//   build/bin/bench_occlusion --benchmark_format=json --benchmark_out=occlusion.json
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <memory>
#include <tuple>
#include <vector>

#include "lnss/core/constants.hpp"
#include "lnss/core/units.hpp"
#include "lnss/shapes/analytic_occluder.hpp"
#include "lnss/shapes/cgal_occluder.hpp"
#include "lnss/shapes/embree_occluder.hpp"
#include "test_meshes.hpp"

using namespace lnss;
using namespace lnss::shapes;

namespace {

constexpr double kA_m = 6378137.0, kB_m = 6356752.314245, kMoonR_m = 1737400.0;
constexpr int kEpochs = 20000;
constexpr int kGps = 31;

struct Workload {
  std::vector<Segment> segs;
  std::vector<std::uint32_t> pose_index;
  std::vector<EpochPoses> poses;
};

const Workload& workload() {
  static const Workload w = [] {
    Workload w;
    const double dt_s = 60.0;
    const double gps_r_m = 26560.0 * units::kKilometre;
    const double gps_n = units::kTwoPi / (43082.0);              // rad/s (half sidereal day)
    const double moon_n = units::kTwoPi / (27.321661 * units::kDay);
    const double lnss_r_m = 5000.0 * units::kKilometre;
    const double lnss_n = units::kTwoPi / (10.0 * units::kHour);
    const double era_rate = constants::kEarthRotationRate_radps;
    const double inc = 55.0 * units::kDegree;
    for (int k = 0; k < kEpochs; ++k) {
      const double t = k * dt_s;
      EpochPoses p;
      p.earth.rotation = Eigen::AngleAxisd(era_rate * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const double ml = moon_n * t;
      p.moon.translation_m = 384400.0 * units::kKilometre *
                             Eigen::Vector3d(std::cos(ml), std::sin(ml) * std::cos(0.09), std::sin(ml) * std::sin(0.09));
      const double lib = 0.11 * std::sin(moon_n * t * 1.01);  // ~6 deg optical libration
      p.moon.rotation = (Eigen::AngleAxisd(ml + units::kPi + lib, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(0.1 * std::cos(ml), Eigen::Vector3d::UnitX())).toRotationMatrix();
      w.poses.push_back(p);
      const double ul = lnss_n * t;
      const Eigen::Vector3d lnss = p.moon.translation_m +
          lnss_r_m * Eigen::Vector3d(std::cos(ul), std::sin(ul) * std::cos(1.0), std::sin(ul) * std::sin(1.0));
      for (int g = 0; g < kGps; ++g) {
        const double raan = (g % 6) * units::kTwoPi / 6.0;
        const double u = gps_n * t + g * 0.7;
        const Eigen::Vector3d r_orb(gps_r_m * std::cos(u), gps_r_m * std::sin(u), 0.0);
        const Eigen::Vector3d r = Eigen::AngleAxisd(raan, Eigen::Vector3d::UnitZ()) *
                                  (Eigen::AngleAxisd(inc, Eigen::Vector3d::UnitX()) * r_orb);
        w.segs.push_back({r, lnss});
        w.pose_index.push_back(static_cast<std::uint32_t>(k));
      }
    }
    return w;
  }();
  return w;
}

const TriangleMesh& moonMesh(int level) {
  static std::map<int, TriangleMesh> cache;
  auto it = cache.find(level);
  if (it == cache.end())
    it = cache.emplace(level, testing::icosphere(level, kMoonR_m, kMoonR_m, kMoonR_m, FrameId::MoonME)).first;
  return it->second;
}

const TriangleMesh& earthMesh() {
  static const TriangleMesh m = testing::icosphere(6, kA_m, kA_m, kB_m, FrameId::ITRF);
  return m;
}

const EmbreeOccluder& embree(int level, EmbreeMode mode, int threads) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<EmbreeOccluder>> cache;
  auto key = std::make_tuple(level, static_cast<int>(mode), threads);
  auto it = cache.find(key);
  if (it == cache.end()) {
    EmbreeOccluderSettings st;
    st.mode = mode;
    st.threads = threads;
    it = cache.emplace(key, std::make_unique<EmbreeOccluder>(earthMesh(), moonMesh(level), st)).first;
  }
  return *it->second;
}

void report(benchmark::State& state, std::size_t n, const std::vector<Blocker>& out) {
  state.counters["LOS_per_s"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  std::size_t blocked = 0;
  for (Blocker b : out) blocked += b != Blocker::None;
  state.counters["blocked_fraction"] = static_cast<double>(blocked) / static_cast<double>(n);
}

void BM_Analytic(benchmark::State& state) {
  const Workload& w = workload();
  AnalyticOccluderSettings st;
  st.threads = static_cast<int>(state.range(0));
  AnalyticOccluder occ(st);
  std::vector<Blocker> out(w.segs.size());
  for (auto _ : state) {
    occ.occludedPosed(w.segs, w.pose_index, w.poses, out);
    benchmark::DoNotOptimize(out.data());
  }
  report(state, w.segs.size(), out);
}

void runEmbree(benchmark::State& state, EmbreeMode mode) {
  const Workload& w = workload();
  const int level = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const EmbreeOccluder& occ = embree(level, mode, threads);
  std::vector<Blocker> out(w.segs.size());
  for (auto _ : state) {
    occ.occludedPosed(w.segs, w.pose_index, w.poses, out);
    benchmark::DoNotOptimize(out.data());
  }
  report(state, w.segs.size(), out);
  state.counters["moon_triangles"] = static_cast<double>(moonMesh(level).size());
  state.counters["embree_rays_per_segment"] =
      static_cast<double>(occ.lastStats().rays_cast) / static_cast<double>(w.segs.size());
}

// Grazing rays only: GPS-shell origins aimed within +-5 km of the Moon's limb, one pose. Every
// segment reaches the mesh, so this is where the mesh engines are compared head to head
// (issue 4: Embree at least 10x CGAL on the same grazing rays).
const std::vector<Segment>& grazingSegments() {
  static const std::vector<Segment> segs = [] {
    std::vector<Segment> v;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> off(-5e3, 5e3);
    const Eigen::Vector3d moon(384400e3, 0, 0);
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d from = 26560e3 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      const Eigen::Vector3d d = (moon - from).normalized();
      const Eigen::Vector3d side = d.cross(Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng))).normalized();
      // Scale the lateral offset so the line passes the Moon's centre at R + off (a graze).
      const double L = (moon - from).norm();
      v.push_back({from, moon + (kMoonR_m + off(rng)) * (L + 1e7) / L * side + 1e7 * d});
    }
    return v;
  }();
  return segs;
}
const BodyPose kGrazingMoonPose{Eigen::Matrix3d::Identity(), Eigen::Vector3d(384400e3, 0, 0)};

void runGrazing(benchmark::State& state, Occluder& occ, std::size_t triangles) {
  occ.setPoses(BodyPose{}, kGrazingMoonPose);
  const auto& segs = grazingSegments();
  std::vector<Blocker> out(segs.size());
  for (auto _ : state) {
    occ.occluded(segs, out);
    benchmark::DoNotOptimize(out.data());
  }
  report(state, segs.size(), out);
  state.counters["moon_triangles"] = static_cast<double>(triangles);
}

void BM_GrazingEmbreeOnly(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  EmbreeOccluderSettings st;
  st.mode = EmbreeMode::EmbreeOnly;
  st.threads = 1;
  EmbreeOccluder occ(earthMesh(), moonMesh(level), st);
  runGrazing(state, occ, moonMesh(level).size());
}

void BM_GrazingCgal(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  CgalAabbOccluder occ(earthMesh(), moonMesh(level));
  // One thread, like the Embree side of this comparison (the CGAL engine uses TBB otherwise).
  tbb::task_arena one(1);
  one.execute([&] { runGrazing(state, occ, moonMesh(level).size()); });
}

void BM_Hybrid(benchmark::State& state) { runEmbree(state, EmbreeMode::Hybrid); }
void BM_EmbreeOnly(benchmark::State& state) { runEmbree(state, EmbreeMode::EmbreeOnly); }

}  // namespace

BENCHMARK(BM_Analytic)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Hybrid)->ArgNames({"moon_level", "threads"})
    ->ArgsProduct({{5, 7, 8}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EmbreeOnly)->ArgNames({"moon_level", "threads"})
    ->ArgsProduct({{5, 7, 8}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GrazingEmbreeOnly)->ArgName("moon_level")->Arg(5)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GrazingCgal)->ArgName("moon_level")->Arg(5)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
