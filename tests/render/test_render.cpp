// lnss::render on synthetic scenes (no Context): a committed reference picture compared within
// pixel-statistics tolerances, a blocked and a clear line of sight found at the pixels where the
// known 3-D geometry projects, and bad input.
//
// Reference: tests/data/render/snapshot_320x240.png, written by this test with
// LNSS_UPDATE_RENDER_REFERENCE=1 (see tests/data/render/README.md).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>
#include <cstdlib>
#include <fstream>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/render/figures.hpp"
#include "lnss/shapes/builders.hpp"

namespace {

using namespace lnss;
using namespace lnss::render;

const Eigen::Vector3d kMoon(3.844e8, 0.0, 0.0);  // [m] Earth at the origin

struct Bodies {
  shapes::TriangleMesh earth = shapes::tessellateEllipsoid(constants::kWgs84A_m, constants::kWgs84B_m, 3, FrameId::ITRF);
  shapes::TriangleMesh moon = shapes::tessellateSphere(constants::kMoonMeanRadius_m, 3, FrameId::MoonME);
};

SnapshotData base(const Bodies& b, const Eigen::Vector3d& lnss_m) {
  SnapshotData d;
  d.title = "test";
  d.earth_mesh = &b.earth;
  d.moon_mesh = &b.moon;
  d.moon_pose.translation_m = kMoon;
  d.sun_direction = Eigen::Vector3d(0.3, -1.0, 0.4).normalized();
  d.lnss_name = "L";
  d.lnss_m = lnss_m;
  return d;
}

SightLine sight(const std::string& prn, const Eigen::Vector3d& g, const Eigen::Vector3d& l, shapes::Blocker b,
                double cn0 = std::nan("")) {
  return {prn, g, l, b, cn0};
}

// The fixed small scene: an LNSS 5000 km over the Moon's pole, five GPS satellites: clear with
// C/N0 above (42) and below (12) the 15 dB-Hz threshold, clear with C/N0 unknown, blocked by the
// Earth, and one whose line leaves behind its own antenna.
SnapshotData fixedScene(const Bodies& b) {
  const Eigen::Vector3d L = kMoon + Eigen::Vector3d(0, 0, 5e6);
  SnapshotData d = base(b, L);
  d.lines = {sight("G01", {0, 2.66e7, 0}, L, shapes::Blocker::None, 42.0),
             sight("G02", {0, -2.66e7, 0}, L, shapes::Blocker::None, 12.0),
             sight("G03", {0, 0, 2.66e7}, L, shapes::Blocker::None),
             sight("G04", {-2.66e7, 0, 0}, L, shapes::Blocker::Earth),
             sight("G05", {1.9e7, 1.9e7, 0}, L, shapes::Blocker::None)};
  d.lines.back().behind_gps_antenna = true;
  d.main_lobe_deg = 25.0;
  d.side_lobe_deg = 36.0;
  d.cn0_threshold_dbhz = 15.0;
  return d;
}

struct Stats {
  double mean_abs = 0.0;     // mean |difference| over every channel [0..255]
  double frac_differ = 0.0;  // fraction of pixels with a channel differing by more than 40
};

Stats compare(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  Stats s;
  if (a.rgba.size() != b.rgba.size()) return {255.0, 1.0};
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    int worst = 0;
    for (int k = 0; k < 3; ++k) {
      const int d = std::abs(int(a.rgba[i + k]) - int(b.rgba[i + k]));
      s.mean_abs += d;
      worst = std::max(worst, d);
    }
    differ += worst > 40;
  }
  s.mean_abs /= static_cast<double>(a.rgba.size() / 4 * 3);
  s.frac_differ = static_cast<double>(differ) / static_cast<double>(a.rgba.size() / 4);
  return s;
}

// Tolerances (see tests/data/render/README.md): llvmpipe rasterises in fixed point and is
// bit-identical for one Mesa/LLVM build; another Mesa release or SIMD width may move MSAA coverage
// on edges and change shading by an LSB, and another FreeType may hint glyphs differently. The
// whole anti-aliasing contribution (4x MSAA against none) on this scene measures 0.90 mean and
// 1.1 % of pixels: a driver change moves edges less than that. Text (FreeType) adds room: 1.5 and
// 1.5 %. A change of content (one line blocked, one C/N0 changed) measures 4.8 and 3.4 %.
constexpr double kMaxMeanAbs = 1.5;
constexpr double kMaxFracDiffer = 0.015;

Image renderSnapshot(const SnapshotData& d, int w, int h) {
  Renderer r({w, h, 4});
  const Font font(findFont());
  return renderFigure(r, font, snapshotFigure(d, w, h));
}

double colourDistance(const std::uint8_t* p, Rgba c) {
  return std::max({std::abs(p[0] / 255.0 - c.r), std::abs(p[1] / 255.0 - c.g), std::abs(p[2] / 255.0 - c.b)});
}

// Along the segment a->b in panel `pan`: the fraction of sample points with a pixel within 1 px
// whose colour is within `tol` of c.
double fractionColoured(const Image& img, const Panel& pan, const Eigen::Vector3d& a, const Eigen::Vector3d& b, Rgba c,
                        double tol, int n = 60) {
  int hits = 0, inside = 0;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d q = pan.camera.project(a + (b - a) * (double(i) / n), pan.width, pan.height);
    const int x = pan.x + int(std::floor(q.x())), y = pan.y + int(std::floor(q.y()));
    if (q.x() < 2 || q.y() < 2 || q.x() > pan.width - 3 || q.y() > pan.height - 3) continue;
    ++inside;
    bool hit = false;
    for (int dy = -1; dy <= 1 && !hit; ++dy)
      for (int dx = -1; dx <= 1 && !hit; ++dx) hit = colourDistance(img.at(x + dx, y + dy), c) < tol;
    hits += hit;
  }
  EXPECT_GT(inside, n / 2) << "the segment should project inside the panel";
  return inside ? double(hits) / inside : 0.0;
}

}  // namespace

TEST(Render, OsmesaGivesAMultisampledGl33OrNewerContext) {
  Renderer r({64, 48, 4});
  const std::string v = r.glVersion();
  EXPECT_NE(v.find("Mesa"), std::string::npos) << v;
  EXPECT_GE(std::stoi(v), 3) << v;
  EXPECT_GE(r.samples(), 2) << "llvmpipe offers 4x MSAA";
}

TEST(Render, FixedSceneMatchesTheCommittedReference) {
  const Bodies b;
  const Image img = renderSnapshot(fixedScene(b), 320, 240);
  const std::string ref_path = std::string(LNSS_TEST_DATA_DIR) + "/render/snapshot_320x240.png";
  if (std::getenv("LNSS_UPDATE_RENDER_REFERENCE")) {
    std::ofstream(ref_path, std::ios::binary) << encodePng(img);
    GTEST_SKIP() << "reference rewritten: " << ref_path;
  }
  const Image ref = readPng(ref_path);
  const Stats s = compare(img, ref);
  EXPECT_LE(s.mean_abs, kMaxMeanAbs);
  EXPECT_LE(s.frac_differ, kMaxFracDiffer);
  // The PNG round trip itself is lossless.
  EXPECT_EQ(decodePng(encodePng(img)).rgba, img.rgba);
}

TEST(Render, TheToleranceSeesASmallChangeOfTheScene) {
  // Same scene, the clear G03 line now blocked by the Moon: a change a reviewer would want
  // flagged must exceed the tolerance (the comparison can fail).
  const Bodies b;
  SnapshotData d = fixedScene(b);
  const Image a = renderSnapshot(d, 320, 240);
  d.lines[2].blocker = shapes::Blocker::Moon;
  d.lines[0].cn0_dbhz = 12.0;
  const Stats s = compare(a, renderSnapshot(d, 320, 240));
  EXPECT_TRUE(s.mean_abs > kMaxMeanAbs || s.frac_differ > kMaxFracDiffer) << s.mean_abs << " " << s.frac_differ;
}

TEST(Render, BlockedLineIsDashedInTheBlockedColourWhereItProjects) {
  // LNSS 3000 km behind the Moon on the Earth-Moon line: G01 (over the Earth's pole) is blocked
  // by the Moon. In the "Moon and LNSS" panel, the part of its line of sight in front of the Moon
  // (5000..2400 km before the Moon centre) must be dashed: blocked colour on part of it only.
  const Bodies b;
  const Eigen::Vector3d L = kMoon + Eigen::Vector3d(3e6, 0, 0);
  SnapshotData d = base(b, L);
  const Eigen::Vector3d G(0, 0, 2.66e7);
  d.lines = {sight("G01", G, L, shapes::Blocker::Moon)};
  const int W = 640, H = 360;
  const Figure f = snapshotFigure(d, W, H);
  Renderer r({W, H, 4});
  const Font font(findFont());
  const Image img = renderFigure(r, font, f);
  const Panel& moon_panel = f.panels.at(2);
  ASSERT_NE(moon_panel.title.find("Moon"), std::string::npos);
  const auto at_x = [&](double x) { return G + (L - G) * ((x - G.x()) / (L.x() - G.x())); };
  const Eigen::Vector3d a = at_x(kMoon.x() - 5.0e6), c = at_x(kMoon.x() - 2.4e6);
  const Rgba blocked = sightColour(d.lines[0], d.cn0_min_dbhz, d.cn0_max_dbhz);
  const double on = fractionColoured(img, moon_panel, a, c, blocked, 0.2);
  EXPECT_GT(on, 0.3) << "the blocked line must be drawn there";
  EXPECT_LT(on, 0.9) << "and dashed";
  // The same geometry drawn as a clear line would be solid and neutral: not what is there.
  EXPECT_LT(fractionColoured(img, moon_panel, a, c, sightColour(SightLine{}, 10, 45), 0.1), 0.1);
  // The legend names the blocking body and the PRN; no colour bar without C/N0 values.
  bool named = false, prn = false;
  for (const auto& e : f.overlay.legend) {
    named |= e.text.find("blocked by the Moon (1)") != std::string::npos;
    prn |= e.text.find("G01") != std::string::npos;
  }
  EXPECT_TRUE(named);
  EXPECT_TRUE(prn);
  EXPECT_FALSE(f.overlay.colour_bar.enabled);
}

TEST(Render, ClearLineIsSolidInItsCn0Colour) {
  const Bodies b;
  const Eigen::Vector3d L = kMoon + Eigen::Vector3d(0, 0, 5e6);
  SnapshotData d = base(b, L);
  const Eigen::Vector3d G(0, 2.66e7, 0);
  d.lines = {sight("G01", G, L, shapes::Blocker::None, 40.0)};
  const int W = 640, H = 360;
  const Figure f = snapshotFigure(d, W, H);
  Renderer r({W, H, 4});
  const Font font(findFont());
  const Image img = renderFigure(r, font, f);
  const Eigen::Vector3d dir = (G - L).normalized();
  const Rgba c = colourMap((40.0 - d.cn0_min_dbhz) / (d.cn0_max_dbhz - d.cn0_min_dbhz));
  EXPECT_GT(fractionColoured(img, f.panels.at(2), L + dir * 1.5e6, L + dir * 4.5e6, c, 0.15), 0.9);
  EXPECT_TRUE(f.overlay.colour_bar.enabled);
}

TEST(Render, BadInputIsAClearError) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THROW(Renderer({0, 120, 4}), UsageError);
  EXPECT_NE(message([] { Renderer({0, 120, 4}); }).find("--width"), std::string::npos);
  EXPECT_NE(message([] { Renderer({160, 100000, 4}); }).find("--height"), std::string::npos);
  EXPECT_THROW(Renderer({8000, 8000, 4}), UsageError);  // more than 8K UHD in total
  EXPECT_THROW(loadTexture("/nonexistent/earth.jpg"), InputError);
  EXPECT_NE(message([] { loadTexture("/nonexistent/earth.jpg"); }).find("/nonexistent/earth.jpg"), std::string::npos);
  const std::string not_png = std::string(LNSS_SOURCE_DIR) + "/CMakeLists.txt";
  EXPECT_THROW(loadTexture(not_png), InputError);
  EXPECT_THROW(readPng(not_png), InputError);
  EXPECT_THROW(decodePng("not a png"), InputError);
  EXPECT_THROW(decodeTexture("not a jpeg", "x.jpg"), InputError);
}

TEST(Render, DebianTextureMapsDecode) {
  // The default maps of `lnss render` (xplanet-images, openuniverse-common; scripts/setup.sh).
  const Texture earth = loadTexture("/usr/share/xplanet/images/earth.jpg");
  EXPECT_EQ(earth.width, 2 * earth.height) << "equirectangular";
  const Texture moon = loadTexture("/usr/share/openuniverse/textures/moon.jpg");
  EXPECT_EQ(moon.width, 2 * moon.height);
  EXPECT_EQ(moon.rgb.size(), static_cast<std::size_t>(moon.width) * moon.height * 3) << "grey expanded to RGB";
}

TEST(Render, FontSearchHonoursLnssFont) {
  const char* old = std::getenv("LNSS_FONT");
  const std::string keep = old ? old : "";
  setenv("LNSS_FONT", "/nonexistent/font.ttf", 1);
  EXPECT_THROW(findFont(), InputError);
  if (old) setenv("LNSS_FONT", keep.c_str(), 1);
  else unsetenv("LNSS_FONT");
  EXPECT_TRUE(std::filesystem::is_regular_file(findFont()));
}

// drapeTexture: oracle by construction. Two samples 10° apart on the equator with 6° discs: a
// texel at each sample's centre carries that sample's colour (colourMap at 0 and 1, 80 % of it
// plus a fifth of the grey base's luminance 0.45); a texel between them goes to the nearer one;
// a texel outside both discs stays the base grey; row 0 is north, column 0 is -180°.
TEST(Drape, NearestSampleInsideItsDiscElseTheBase) {
  const double d = std::numbers::pi / 180.0;
  const std::vector<lnss::render::DrapeSample> s = {{0.0, 0.0, 6.0 * d, 10.0}, {0.0, 10.0 * d, 6.0 * d, 20.0}};
  const lnss::render::Texture t = lnss::render::drapeTexture(s, 10.0, 20.0, nullptr, 720);  // 0.5°/texel
  ASSERT_EQ(t.width, 720);
  ASSERT_EQ(t.height, 360);
  auto texel = [&](double lat_deg, double lon_deg) {
    const int row = static_cast<int>((90.0 - lat_deg) / 0.5), col = static_cast<int>((lon_deg + 180.0) / 0.5);
    return std::array<int, 3>{t.rgb[3 * (row * 720 + col)], t.rgb[3 * (row * 720 + col) + 1], t.rgb[3 * (row * 720 + col) + 2]};
  };
  auto expect = [&](double f) {
    const lnss::render::Rgba m = lnss::render::colourMap(f);
    return std::array<int, 3>{static_cast<int>(std::lround((0.8 * m.r + 0.09) * 255)), static_cast<int>(std::lround((0.8 * m.g + 0.09) * 255)),
                              static_cast<int>(std::lround((0.8 * m.b + 0.09) * 255))};
  };
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_NEAR(texel(0.1, 0.1)[ch], expect(0.0)[ch], 1) << ch;
    EXPECT_NEAR(texel(0.1, 10.1)[ch], expect(1.0)[ch], 1) << ch;
    EXPECT_NEAR(texel(0.1, 3.9)[ch], expect(0.0)[ch], 1) << ch;   // nearer the first
    EXPECT_NEAR(texel(0.1, 6.1)[ch], expect(1.0)[ch], 1) << ch;   // nearer the second
    EXPECT_NEAR(texel(30.1, 0.1)[ch], 115, 1) << ch;              // outside: grey 0.45
    EXPECT_NEAR(texel(0.1, -7.1)[ch], 115, 1) << ch;
  }
}
