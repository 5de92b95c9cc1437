// Polar stereographic DEMs (LOLA polar GDR shape) and the DEM surface mesh. Fixtures: the small
// generated files of tests/data/dem, written with their oracle polar_dem_spots.json by
// scripts/fixtures/make_polar_dem_fixtures.py (numpy; each pixel's latitude and longitude from
// the LOLA catalogue's inverse equations DSMAP_POLAR.CAT, bilinear heights in pixel space from
// Snyder's forward equations: no code shared with shapes/dem.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/shapes/dem.hpp"
#include "lnss/shapes/mesh_check.hpp"

using namespace lnss;
using namespace lnss::shapes;
namespace fs = std::filesystem;

namespace {
const fs::path kDir = fs::path(LNSS_TEST_DATA_DIR) / "dem";
constexpr double kR = 1737.4e3;

nlohmann::json spots() {
  std::ifstream f(kDir / "polar_dem_spots.json");
  return nlohmann::json::parse(f);
}

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

//! The south cap's label with `from` replaced by `to`, in a scratch folder with its image.
fs::path editedSouthCap(const std::string& tag, const std::string& from, const std::string& to) {
  std::string lbl = readText(kDir / "south_cap.lbl");
  const auto at = lbl.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) lbl.replace(at, from.size(), to);
  const fs::path d = fs::temp_directory_path() / ("lnss_polar_dem_" + tag);
  fs::create_directories(d);
  std::ofstream(d / "south_cap.lbl", std::ios::binary) << lbl;
  fs::copy_file(kDir / "south_cap.img", d / "south_cap.img", fs::copy_options::overwrite_existing);
  return d / "south_cap.lbl";
}

std::string refusedField(const fs::path& label) {
  try {
    readPds3Dem(label);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(accepted)";
}
}  // namespace

// Each file's pixels sit where the catalogue equations put them: the radius sampled at the
// catalogue's lat/lon of a pixel is that pixel's height (bilinear at a centre; 1e-6 m is the
// round-off of the projection, the integer files hold exact 0.5 m steps, the km floats 0.2 mm).
// Off-centre points agree with numpy's bilinear interpolation in pixel space likewise.
TEST(PolarDem, PixelsAndPointsMatchTheCatalogueEquations) {
  const nlohmann::json j = spots();
  for (const auto& [name, tol_m] : {std::pair{"south_cap", 1e-6}, std::pair{"south_cap_float", 2e-4},
                                    std::pair{"north_cap", 1e-6}, std::pair{"north_cap_ieee", 1e-6}}) {
    SCOPED_TRACE(name);
    const Dem d = readPds3Dem(kDir / (std::string(name) + ".lbl"));
    ASSERT_EQ(d.projection, DemProjection::PolarStereographic);
    EXPECT_EQ(d.offset_m, kR);
    const nlohmann::json& f = j["files"][name];
    for (const auto& p : f["pixels"]) {
      const double lat = p["lat_deg"].get<double>() * units::kDegree, lon = p["lon_deg"].get<double>() * units::kDegree;
      EXPECT_NEAR(d.height_m(p["line"], p["sample"]), p["height_m"].get<double>(), tol_m);
      EXPECT_TRUE(d.covers(lat, lon));
      EXPECT_NEAR(d.radiusAt_m(lat, lon) - kR, p["height_m"].get<double>(), tol_m) << p.dump();
    }
    for (const auto& p : f["points"]) {
      const double lat = p["lat_deg"].get<double>() * units::kDegree, lon = p["lon_deg"].get<double>() * units::kDegree;
      EXPECT_NEAR(d.radiusAt_m(lat, lon) - kR, p["height_m"].get<double>(), std::max(tol_m, 1e-6)) << p.dump();
    }
    EXPECT_NEAR(d.capEdgeLatitude_rad() / units::kDegree, std::fabs(f["edge_lat_deg"].get<double>()), 1e-9);
    EXPECT_NEAR(d.minHeight_m(), f["min_height_m"].get<double>(), tol_m);
    EXPECT_NEAR(d.maxHeight_m(), f["max_height_m"].get<double>(), tol_m);
  }
}

// Coverage: the other hemisphere and points beyond the image are outside; the inscribed circle
// is inside at every longitude; the global description names the cap's edge.
TEST(PolarDem, CoverageIsTheImage) {
  const Dem s = readPds3Dem(kDir / "south_cap.lbl");
  const double edge = s.capEdgeLatitude_rad();
  for (double lon_deg = 0.0; lon_deg < 360.0; lon_deg += 7.5) {
    EXPECT_TRUE(s.covers(-edge, lon_deg * units::kDegree)) << lon_deg;
    EXPECT_FALSE(s.covers(-edge + 1.0 * units::kDegree, lon_deg * units::kDegree)) << lon_deg;  // beyond the corners too
  }
  EXPECT_FALSE(s.covers(edge, 0.0));
  const DemCoverage c = DemSurface::of({s}).coverage();
  EXPECT_FALSE(c.global);
  EXPECT_TRUE(c.covers(-89.0 * units::kDegree));
  EXPECT_FALSE(c.covers(-80.0 * units::kDegree));
  EXPECT_NE(c.describe().find("south_cap.img (lat <= -88.0"), std::string::npos) << c.describe();
}

// The cap over its reference sphere meshes closed and outward (checkMesh, no repair); the cap's
// vertices carry its terrain (the crater floor 2.3 km down at the pole, the tilt up to 59 m), and
// beyond it the mesh is the 1737.4 km sphere.
TEST(PolarDem, CapOverSphereMeshesClosed) {
  const DemSurface surface = DemSurface::of({readPds3Dem(kDir / "south_cap.lbl")});
  TriangleMesh m = surfaceToMesh(surface, 1, FrameId::MoonME);
  // The pole sits between four pixel centres 0.71 km out on the bowl: -1150 (1 + cos(pi 0.71/12)) m.
  EXPECT_NEAR(m.vertices_m.back().z(), -(kR - 2280.3), 0.6);  // the south pole vertex: the bowl's floor
  EXPECT_NEAR(m.vertices_m.front().z(), kR, 1e-6);            // the north pole: the sphere
  // Every vertex the cap does not cover (beyond its image) is on the sphere.
  const Dem& cap = surface.dems[0];
  for (const Eigen::Vector3d& v : m.vertices_m) {
    if (!cap.covers(std::asin(v.z() / v.norm()), std::atan2(v.y(), v.x()))) {
      ASSERT_NEAR(v.norm(), kR, 1e-6);
    }
  }
  const MeshReport rep = checkMesh(m, /*repair=*/false, kR);
  EXPECT_TRUE(rep.repairs.empty());
  EXPECT_NEAR(rep.min_radius_m, kR - 2280.3, 0.6);
  EXPECT_GT(rep.max_radius_m, kR + 50.0);
  // Columns enough for the 1 km spacing at the cap's rim: 2 pi 59.5 km / 1 km -> 374 (more than
  // the sphere's 1° columns, 360); decimated by 2 the sphere's 360 suffice.
  EXPECT_NE(m.name.find("x374"), std::string::npos) << m.name;
  EXPECT_NE(surfaceToMesh(surface, 2, FrameId::MoonME).name.find("x360"), std::string::npos);
}

// Two caps (south and north) over the sphere: one closed mesh with both craters' terrain.
TEST(PolarDem, TwoCapsMeshClosed) {
  const DemSurface surface =
      DemSurface::of({readPds3Dem(kDir / "south_cap.lbl"), readPds3Dem(kDir / "north_cap.lbl")});
  TriangleMesh m = surfaceToMesh(surface, 1, FrameId::MoonME);
  EXPECT_TRUE(checkMesh(m, false, kR).repairs.empty());
  const DemCoverage c = surface.coverage();
  EXPECT_TRUE(c.covers(89.5 * units::kDegree));
  EXPECT_TRUE(c.covers(-89.5 * units::kDegree));
  EXPECT_FALSE(c.covers(0.0));
}

// Bad labels are refused naming the field; nothing is guessed.
TEST(PolarDem, BadProjectionsAreRefusedNamingTheField) {
  EXPECT_EQ(refusedField(editedSouthCap("clat", "CENTER_LATITUDE = -90.0", "CENTER_LATITUDE = -80.0")), "CENTER_LATITUDE");
  EXPECT_EQ(refusedField(editedSouthCap("rot", "MAP_PROJECTION_ROTATION = 0.0", "MAP_PROJECTION_ROTATION = 45.0")),
            "MAP_PROJECTION_ROTATION");
  EXPECT_EQ(refusedField(editedSouthCap("type", "\"POLAR STEREOGRAPHIC\"", "\"ORTHOGRAPHIC\"")), "MAP_PROJECTION_TYPE");
  EXPECT_EQ(refusedField(editedSouthCap("scale", "MAP_SCALE = 1.0 <KM/PIXEL>", "MAP_SCALEX = 1.0")), "MAP_SCALE");
  EXPECT_EQ(refusedField(editedSouthCap("unit", "MAP_SCALE = 1.0 <KM/PIXEL>", "MAP_SCALE = 1.0 <DEG/PIXEL>")), "MAP_SCALE");
  EXPECT_EQ(refusedField(editedSouthCap("off", "LINE_PROJECTION_OFFSET = 59.5", "LINE_PROJECTION_OFFSET = 400.5")),
            "LINE_PROJECTION_OFFSET");
  EXPECT_EQ(refusedField(editedSouthCap("hunit", "UNIT = METER", "UNIT = FEET")), "UNIT");
  // 32 bits are reals only: a 32-bit integer type is refused, not misread.
  EXPECT_EQ(refusedField(editedSouthCap("bits", "SAMPLE_BITS = 16", "SAMPLE_BITS = 32")), "SAMPLE_TYPE");
  // A regional simple cylindrical grid would be misplaced as a global one: refused.
  std::string lbl = readText(kDir / "south_cap.lbl");
  lbl.replace(lbl.find("\"POLAR STEREOGRAPHIC\""), 21, "\"SIMPLE CYLINDRICAL\"\n  MAXIMUM_LATITUDE = -60.0");
  const fs::path d = fs::temp_directory_path() / "lnss_polar_dem_regional";
  fs::create_directories(d);
  std::ofstream(d / "south_cap.lbl", std::ios::binary) << lbl;
  fs::copy_file(kDir / "south_cap.img", d / "south_cap.img", fs::copy_options::overwrite_existing);
  EXPECT_EQ(refusedField(d / "south_cap.lbl"), "MAXIMUM_LATITUDE");
  // Two caps of one pole, or no DEM at all.
  const Dem s = readPds3Dem(kDir / "south_cap.lbl");
  EXPECT_THROW(DemSurface::of({s, s}), InputError);
  EXPECT_THROW(DemSurface::of({}), InputError);
  // A polar cap is not a global grid.
  EXPECT_THROW(demToMesh(s, 1), InputError);
}
