// Speed of the foundation's hot paths: time-scale conversion, frame transforms, ephemerides,
// SGP4, a GPS satellite's state through the pipeline, and the visibility kernel's atan2. Figures are quoted in docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "lnss/core/fast_atan2.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/gnss/sgp4.hpp"
#include "lnss/gnss/tle.hpp"
#include "lnss/scene/scene.hpp"

using namespace lnss;

namespace {
const Epoch kT0 = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);

const pipeline::Environment& paperContext() {
  static const pipeline::Environment ctx(scene::loadScene(std::string(LNSS_SOURCE_DIR) + "/scenes/paper.toml"));
  return ctx;
}
}  // namespace

static void BM_EpochParseIso8601(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(Epoch::parse("2025-11-09T12:34:56.789", TimeScale::UTC));
}
BENCHMARK(BM_EpochParseIso8601);

static void BM_EpochToJd2Tdb(benchmark::State& st) {
  Epoch t = kT0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(t.toJd2(TimeScale::TDB));
    t = t + Duration::seconds(60.0);
  }
}
BENCHMARK(BM_EpochToJd2Tdb);

// The Moon's geocentric state from one ephemeris backend, every 60 s.
template <class Backend>
static void BM_MoonGeocentric(benchmark::State& st) {
  const Backend eph;
  Epoch t = kT0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(eph.state(Body::Moon, Body::Earth, t));
    t = t + Duration::seconds(60.0);
  }
}
BENCHMARK_TEMPLATE(BM_MoonGeocentric, ErfaEphemeris);
BENCHMARK_TEMPLATE(BM_MoonGeocentric, SwissEphemeris);

static void BM_FrameTransform(benchmark::State& st) {
  const ErfaEphemeris eph;
  const EphemerisBodyStates bodies(eph);
  const FrameService frames(bodies);
  const auto from = static_cast<FrameId>(st.range(0));
  const auto to = static_cast<FrameId>(st.range(1));
  Epoch t = kT0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(frames.transform(from, to, t));
    t = t + Duration::seconds(60.0);
  }
  st.SetLabel(std::string(toString(from)) + "->" + std::string(toString(to)));
}
BENCHMARK(BM_FrameTransform)
    ->Args({static_cast<int>(FrameId::ITRF), static_cast<int>(FrameId::GCRF)})
    ->Args({static_cast<int>(FrameId::MoonPA), static_cast<int>(FrameId::MoonInertial)})
    ->Args({static_cast<int>(FrameId::EarthMoonRotating), static_cast<int>(FrameId::MoonInertial)});

static void BM_Sgp4GpsTeme(benchmark::State& st) {
  const auto& ctx = paperContext();
  (void)ctx;
  const auto tles = gnss::readTleFile("/usr/share/rtklib/TLE_20201201txt.txt");
  const gnss::TleElements* gps = nullptr;
  for (const auto& t : tles)
    if (t.catalog_number == 24876) gps = &t;  // G13, GPS IIR-02
  const gnss::Sgp4Propagator sgp4(*gps);
  double m = 0.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(sgp4.propagateTeme(m));
    m += 1.0;
  }
}
BENCHMARK(BM_Sgp4GpsTeme);

static void BM_ContextGpsStateGcrf(benchmark::State& st) {
  const pipeline::Environment& ctx = paperContext();
  Epoch t = kT0;
  for (auto _ : st) {
    for (const gnss::GpsSatellite& g : ctx.gps()) benchmark::DoNotOptimize(pipeline::computeState(ctx, g.id(), t, FrameId::GCRF));
    t = t + Duration::seconds(60.0);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(ctx.gps().size()));
}
BENCHMARK(BM_ContextGpsStateGcrf);

// atan2 per call over 4096 arguments: random octants (an azimuth) or angles in [0, 0.4] rad
// (an off-boresight angle from the Moon: predictable octant), glibc's and lnss::fastAtan2.
static void BM_Atan2(benchmark::State& st) {
  const bool fast = st.range(0) != 0, random_octant = st.range(1) != 0;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0), small(0.0, 0.4);
  std::vector<double> y(4096), x(4096), out(4096);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double t = small(rng);
    y[i] = random_octant ? u(rng) : 3e7 * std::sin(t);
    x[i] = random_octant ? u(rng) : 3e7 * std::cos(t);
  }
  for (auto _ : st) {
    for (std::size_t i = 0; i < y.size(); ++i) out[i] = fast ? fastAtan2(y[i], x[i]) : std::atan2(y[i], x[i]);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(y.size()));
}
BENCHMARK(BM_Atan2)->ArgNames({"fast", "random_octant"})->Args({0, 1})->Args({1, 1})->Args({0, 0})->Args({1, 0});

BENCHMARK_MAIN();
