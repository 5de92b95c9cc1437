// LOLA LDEM_4 (PDS3) reader and terrain mesh. Oracle: /work/shared/reference/README.md §4 (spot
// values and extremes from an independent numpy read of the same file, V3.0, MD5 4d0326ed...).
// DN are multiples of 0.5 m, so spot values compare exactly (tolerance 1e-9 m: rounding only).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/shapes/builders.hpp"
#include "lnss/shapes/dem.hpp"
#include "lnss/shapes/mesh_check.hpp"

using namespace lnss;
using namespace lnss::shapes;
namespace fs = std::filesystem;

namespace {
const fs::path kDir = fs::path(LNSS_SHARED_REFERENCE_DIR) / "moon-dem";

#define LNSS_NEED_LDEM()                                                              \
  if (!fs::exists(kDir / "LDEM_4.LBL") || !fs::exists(kDir / "LDEM_4.IMG")) {         \
    GTEST_SKIP() << "LDEM_4 not found in " << kDir;                                   \
  }

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

//! A scratch directory with a (possibly edited) label and (possibly cut) image.
fs::path scratch(const std::string& tag, const std::string& label_text, std::size_t image_bytes) {
  const fs::path d = fs::temp_directory_path() / ("lnss_dem_" + tag);
  fs::create_directories(d);
  std::ofstream(d / "LDEM_4.LBL", std::ios::binary) << label_text;
  const std::string img = readText(kDir / "LDEM_4.IMG");
  std::ofstream(d / "LDEM_4.IMG", std::ios::binary).write(img.data(),
                                                          static_cast<std::streamsize>(image_bytes));
  return d;
}
}  // namespace

TEST(Ldem4, LabelLayout) {
  LNSS_NEED_LDEM();
  const Pds3Label label = parsePds3Label(readText(kDir / "LDEM_4.LBL"), "LDEM_4.LBL");
  const DemLayout l = demLayout(label, "LDEM_4.LBL");
  EXPECT_EQ(l.lines, 720);
  EXPECT_EQ(l.samples, 1440);
  EXPECT_TRUE(l.little_endian);
  EXPECT_EQ(l.scale_m, 0.5);
  EXPECT_EQ(l.offset_m, 1737400.0);
  EXPECT_EQ(l.image_file, "LDEM_4.IMG");
}

TEST(Ldem4, SpotValuesAndExtremesFromReferenceReadme) {
  LNSS_NEED_LDEM();
  const Dem d = readPds3Dem(kDir / "LDEM_4.LBL");
  struct Spot { int line, sample; double h_m; };
  for (const Spot s : {Spot{359, 0, -796.0}, Spot{360, 1439, -722.0}, Spot{0, 0, -119.5},
                       Spot{719, 0, 102.5}, Spot{357, 93, -1883.0}, Spot{255, 14, -1924.5}}) {
    EXPECT_NEAR(d.height_m(s.line, s.sample), s.h_m, 1e-9) << s.line << "," << s.sample;
    EXPECT_NEAR(d.radius_m(s.line, s.sample), s.h_m + 1737400.0, 1e-9);
  }
  EXPECT_EQ(d.minHeight_m(), -8878.5);
  EXPECT_EQ(d.maxHeight_m(), 10504.0);
  // At a pixel centre the bilinear sample is the pixel: Apollo 11 pixel (357, 93) centre.
  const double lat = (90.0 - 357.5 / 4.0) * units::kDegree, lon = (93.5 / 4.0) * units::kDegree;
  EXPECT_NEAR(d.radiusAt_m(lat, lon), 1737400.0 - 1883.0, 1e-6);
  // Seam: lon 0 lies halfway between samples 1439 and 0; 360° and -360° wrap to it.
  const double lat0 = (90.0 - 359.5 / 4.0) * units::kDegree;
  const double mid = 0.5 * (d.radius_m(359, 1439) + d.radius_m(359, 0));
  EXPECT_NEAR(d.radiusAt_m(lat0, 0.0), mid, 1e-6);
  EXPECT_NEAR(d.radiusAt_m(lat0, 2.0 * units::kPi), mid, 1e-6);
  EXPECT_NEAR(d.radiusAt_m(lat0, -2.0 * units::kPi), mid, 1e-6);
  // Beyond the outermost row centre the latitude clamps: the pole reads row 0 (interpolated in lon).
  EXPECT_NEAR(d.radiusAt_m(0.5 * units::kPi, 0.125 * units::kDegree), d.radius_m(0, 0), 1e-6);
}

// The reader must follow SAMPLE_TYPE: the same bytes declared MSB_INTEGER give ±16 km garbage
// (README §4), i.e. heights outside the real range [-8878.5, 10504] m.
TEST(Ldem4, ReadingBigEndianGivesGarbage) {
  LNSS_NEED_LDEM();
  std::string lbl = readText(kDir / "LDEM_4.LBL");
  const auto at = lbl.find("LSB_INTEGER");
  ASSERT_NE(at, std::string::npos);
  lbl.replace(at, 11, "MSB_INTEGER");
  const fs::path dir = scratch("msb", lbl, 2073600);
  const Dem wrong = readPds3Dem(dir / "LDEM_4.LBL");
  EXPECT_GT(std::max(-wrong.minHeight_m(), wrong.maxHeight_m()), 15000.0);
  EXPECT_NE(wrong.height_m(359, 0), -796.0);
}

TEST(Ldem4, TruncatedImageIsRefusedNamingFileAndField) {
  LNSS_NEED_LDEM();
  const fs::path dir = scratch("cut", readText(kDir / "LDEM_4.LBL"), 1000000);
  try {
    readPds3Dem(dir / "LDEM_4.LBL");
    FAIL() << "accepted a truncated image";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("LDEM_4.IMG"), std::string::npos) << e.what();
    EXPECT_NE(e.field().find("LINES"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::string lbl = readText(kDir / "LDEM_4.LBL");
  const auto bits = lbl.find("16", lbl.find("SAMPLE_BITS"));
  ASSERT_NE(bits, std::string::npos);
  lbl.replace(bits, 2, "32");  // 32-bit samples are not supported: refused, not misread
  const fs::path dir2 = scratch("bits", lbl, 2073600);
  EXPECT_THROW(readPds3Dem(dir2 / "LDEM_4.LBL"), InputError);
}

// The terrain mesh is closed and outward by construction; checkMesh confirms with no repair.
// Vertex radii are bilinear samples, so they stay within the DEM's radius range.
TEST(Ldem4, CoarseMeshPassesCheckMesh) {
  LNSS_NEED_LDEM();
  const Dem d = readPds3Dem(kDir / "LDEM_4.LBL");
  TriangleMesh m = demToMesh(d, 8, FrameId::MoonME);
  EXPECT_EQ(m.triangles.size(), 2u * 180u * 89u);
  const MeshReport r = checkMesh(m, false, constants::kMoonMeanRadius_m);
  EXPECT_TRUE(r.repairs.empty()) << r.summary();
  EXPECT_GE(r.min_radius_m, 1737400.0 - 8878.5 - 1e-6);
  EXPECT_LE(r.max_radius_m, 1737400.0 + 10504.0 + 1e-6);
}

TEST(Ldem4, ThreeHundredThousandTriangleMeshTiming) {
  LNSS_NEED_LDEM();
  const Dem d = readPds3Dem(kDir / "LDEM_4.LBL");
  TriangleMesh m = demToMeshGrid(d, 300, 500, FrameId::MoonME);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshReport r = checkMesh(m, false, constants::kMoonMeanRadius_m);
  const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.repairs.empty());
  std::printf("checkMesh on %zu triangles: %.2f s; %s\n", r.triangles, dt_s, r.summary().c_str());
  // Terrain level of detail: 299k -> 30k triangles stays a valid closed mesh (simplify re-checks
  // it and throws otherwise); its vertices stay within the DEM's radius range, up to the
  // Lindstrom-Turk placement that may leave it by a fraction of a relief step (1 km allowed).
  const auto t1 = std::chrono::steady_clock::now();
  TriangleMesh lod = simplify(m, 30000);
  std::printf("simplify %zu -> %zu triangles: %.2f s, radius %.1f..%.1f m\n", m.triangles.size(),
              lod.triangles.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(),
              lod.minRadius_m(), lod.maxRadius_m());
  EXPECT_GE(lod.minRadius_m(), 1737400.0 - 8878.5 - 1000.0);
  EXPECT_LE(lod.maxRadius_m(), 1737400.0 + 10504.0 + 1000.0);
}
