// lnss::render: a 1920x1080 visibility snapshot (four panels, 31 lines of sight, beam cones,
// legend) with a 1.3 M-triangle Moon (icosphere level 8: 20·4^8 = 1 310 720 triangles) and the
// Debian Earth and Moon maps. Target: under 2 s per picture on the 2-core development machine.
// Arg 1: as `lnss render` draws it (a coarse proxy sphere wherever a body covers < 80 px radius);
// arg 0: no proxy, the full 1.3 M triangles rasterised in every panel that shows the Moon.
// Arg 2 adds the PNG encoding. Every iteration uploads the meshes again, as `lnss render` does.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "lnss/core/constants.hpp"
#include "lnss/render/figures.hpp"
#include "lnss/shapes/builders.hpp"

namespace {

using namespace lnss;
using namespace lnss::render;

struct Fixture {
  shapes::TriangleMesh earth = shapes::tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, 6, FrameId::ITRF);
  shapes::TriangleMesh moon = shapes::tessellateSphere(constants::kMoonMeanRadius_m, 8, FrameId::MoonME);
  std::optional<Texture> earth_tex, moon_tex;
  SnapshotData data;

  Fixture() {
    if (std::filesystem::exists("/usr/share/xplanet/images/earth.jpg"))
      earth_tex = loadTexture("/usr/share/xplanet/images/earth.jpg");
    if (std::filesystem::exists("/usr/share/openuniverse/textures/moon.jpg"))
      moon_tex = loadTexture("/usr/share/openuniverse/textures/moon.jpg");
    const Eigen::Vector3d M(3.3e8, 1.6e8, 6.0e7);  // the Moon, roughly, in GCRF [m]
    data.title = "bench";
    data.earth_mesh = &earth;
    data.moon_mesh = &moon;
    data.moon_pose.translation_m = M;
    data.earth_texture = earth_tex ? &*earth_tex : nullptr;
    data.moon_texture = moon_tex ? &*moon_tex : nullptr;
    data.sun_direction = Eigen::Vector3d(1, 0.2, 0.1).normalized();
    data.lnss_name = "ELFO";
    data.lnss_m = M + Eigen::Vector3d(-2e6, 3e6, 8e6);
    for (int i = 0; i <= 400; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 400;
      data.lnss_track_m.push_back(M + Eigen::Vector3d(-2e6 * std::cos(a), 3e6 * std::cos(a), 9e6 * std::sin(a)));
    }
    // 31 GPS satellites on six planes of the 26 560 km shell.
    for (int k = 0; k < 31; ++k) {
      const double raan = (k % 6) * std::numbers::pi / 3, u = k * 0.7, inc = 55.0 * std::numbers::pi / 180;
      const Eigen::Vector3d r(std::cos(raan) * std::cos(u) - std::sin(raan) * std::sin(u) * std::cos(inc),
                              std::sin(raan) * std::cos(u) + std::cos(raan) * std::sin(u) * std::cos(inc),
                              std::sin(u) * std::sin(inc));
      SightLine l;
      l.prn = "G" + std::string(k < 9 ? "0" : "") + std::to_string(k + 1);
      l.gps_m = 2.656e7 * r;
      l.lnss_m = data.lnss_m;
      l.blocker = r.dot(M.normalized()) < -0.2 ? shapes::Blocker::Earth : shapes::Blocker::None;
      l.cn0_dbhz = 15.0 + 25.0 * (k % 5) / 4.0;
      data.lines.push_back(l);
    }
    data.main_lobe_deg = 23.5;
    data.side_lobe_deg = 60.0;
  }
};

void BM_Snapshot1080p(benchmark::State& state) {
  static const Fixture fx;
  Renderer r({1920, 1080, 4});
  const Font font(findFont());
  const bool lod = state.range(0) != 0, encode = state.range(0) == 2;
  std::size_t bytes = 0;
  for (auto _ : state) {
    Figure f = snapshotFigure(fx.data, 1920, 1080);
    if (!lod)
      for (auto& b : f.scene.bodies) b.far_mesh = nullptr;
    const Image img = renderFigure(r, font, f);
    if (encode) bytes = encodePng(img).size();
    benchmark::DoNotOptimize(img.rgba.data());
  }
  state.counters["moon_triangles"] = static_cast<double>(fx.moon.size());
  state.counters["png_bytes"] = static_cast<double>(bytes);
  state.SetLabel(!lod ? "full mesh everywhere" : encode ? "level of detail + PNG" : "level of detail");
}
BENCHMARK(BM_Snapshot1080p)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
