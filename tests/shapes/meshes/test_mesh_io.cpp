// assimp import/export: an OBJ written here (a 2 km cube in kilometres, quads) comes back
// triangulated, scaled to metres, closed and outward. Oracle: the cube's closed-form volume.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/shapes/mesh_check.hpp"
#include "lnss/shapes/mesh_io.hpp"

using namespace lnss;
using namespace lnss::shapes;

namespace {
const char* kCubeObj =
    "# 2 km cube centred on the origin, km, CCW quads from outside\n"
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

std::filesystem::path tempFile(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("lnss_meshes_" + name);
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(MeshIo, ObjInKilometresRoundTrip) {
  const auto path = tempFile("cube.obj", kCubeObj);
  MeshImportSettings s;
  s.unit_m = units::kKilometre;
  s.frame = FrameId::MoonME;
  TriangleMesh m = importMesh(path, s);
  EXPECT_EQ(m.frame, FrameId::MoonME);
  EXPECT_EQ(m.vertices_m.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  const MeshReport r = checkMesh(m, false);
  EXPECT_TRUE(r.repairs.empty()) << r.summary();
  EXPECT_NEAR(r.volume_m3, 8e9, 1e-3);                 // (2000 m)^3, exact in float
  EXPECT_NEAR(r.max_radius_m, std::sqrt(3.0) * 1000.0, 1e-9);

  // Export to PLY and OBJ, re-import: same volume (coordinates are exact in float).
  for (const char* fmt : {"ply", "obj"}) {
    const auto out = std::filesystem::temp_directory_path() / (std::string("lnss_meshes_out.") + fmt);
    exportMesh(m, out, fmt);
    TriangleMesh back = importMesh(out, MeshImportSettings{});
    const MeshReport rb = checkMesh(back, false);
    EXPECT_NEAR(rb.volume_m3, 8e9, 1e-3) << fmt;
  }
}

TEST(MeshIo, FromMemoryAndAxes) {
  const std::string text = kCubeObj;
  MeshImportSettings s;
  s.file_to_body << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // a proper rotation (cyclic axis permutation)
  TriangleMesh m = importMeshFromMemory(
      std::span(reinterpret_cast<const std::byte*>(text.data()), text.size()), "obj", s);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(checkMesh(m, false).volume_m3, 8.0, 1e-12);
}

// A unit tetrahedron in ASCII PLY; oracle: volume 1/6.
TEST(MeshIo, PlyTetrahedron) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  TriangleMesh m = importMesh(tempFile("tetra.ply", ply), MeshImportSettings{});
  EXPECT_NEAR(checkMesh(m, false).volume_m3, 1.0 / 6.0, 1e-12);
  // Regression (fuzz_mesh_import): a control byte in a header line, no end_header: assimp
  // 5.2.5 loops forever on it; the header pre-check refuses it.
  const std::string bad = "ply\nformat ascii 1.0\nelement vertex 4\nproperty\x18" "float  0 0\n0 1 0\n";
  try {
    importMesh(tempFile("bad.ply", bad), MeshImportSettings{});
    FAIL() << "accepted a malformed PLY header";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "PLY header");
  }
}

// STL stores one vertex triple per facet; welding bit-identical positions makes it closed.
TEST(MeshIo, StlTetrahedronIsWelded) {
  std::string stl = "solid t\n";
  const char* tris[4][3] = {{"0 0 0", "0 1 0", "1 0 0"}, {"0 0 0", "1 0 0", "0 0 1"},
                            {"0 0 0", "0 0 1", "0 1 0"}, {"1 0 0", "0 1 0", "0 0 1"}};
  for (auto& t : tris) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (const char* v : t) stl += std::string("   vertex ") + v + "\n";
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid t\n";
  TriangleMesh m = importMesh(tempFile("tetra.stl", stl), MeshImportSettings{});
  EXPECT_EQ(m.vertices_m.size(), 4u);
  EXPECT_NEAR(checkMesh(m, false).volume_m3, 1.0 / 6.0, 1e-12);
  // The same bytes declared as glb are refused, not sniffed into the STL (or any other) parser.
  EXPECT_THROW(importMeshFromMemory(std::span(reinterpret_cast<const std::byte*>(stl.data()),
                                              stl.size()),
                                    "glb", MeshImportSettings{}),
               InputError);
}

TEST(MeshIo, BadInputsThrow) {
  EXPECT_THROW(importMesh("/nonexistent/lnss.obj", MeshImportSettings{}), InputError);
  const auto garbage = tempFile("garbage.obj", "this is not a mesh\n");
  EXPECT_THROW(importMesh(garbage, MeshImportSettings{}), InputError);
  MeshImportSettings neg;
  neg.unit_m = -1.0;
  EXPECT_THROW(importMesh(tempFile("cube2.obj", kCubeObj), neg), InputError);
  EXPECT_THROW(importMesh(tempFile("cube.off", "OFF\n"), MeshImportSettings{}), InputError);
  // Regression (fuzz_mesh_import): this OFF made assimp 5.2.5's Triangulate step abort the
  // process (ai_assert). Faces are now validated before post-processing, and OFF is outside the
  // accepted formats, so it is refused (by the format check first).
  const std::string bad_off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0313\n   0 3 2\x0f"
                              "3 1 2 3\n";
  EXPECT_THROW(importMeshFromMemory(std::span(reinterpret_cast<const std::byte*>(bad_off.data()),
                                              bad_off.size()),
                                    "off", MeshImportSettings{}),
               InputError);
  // An open OBJ (one face missing) imports, and checkMesh refuses it.
  const std::string open = std::string(kCubeObj).substr(0, std::string(kCubeObj).rfind("f "));
  TriangleMesh m = importMesh(tempFile("open.obj", open), MeshImportSettings{});
  EXPECT_THROW(checkMesh(m, true), InputError);
}
