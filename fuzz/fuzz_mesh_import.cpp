// libFuzzer: byte 0 picks an assimp format hint (obj, ply, stl, glb, gltf), the rest is the
// file; what imports goes through checkMesh(repair = true). Only lnss::Error may escape.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/shapes/mesh_check.hpp"
#include "lnss/shapes/mesh_io.hpp"

// Found by this target (2026-12): assimp 5.2.5's STL importer leaks its aiMesh objects when it
// throws on a malformed facet (LeakSanitizer, allocations inside libassimp.so, not in lnss).
// Leaks whose stack passes through libassimp are suppressed; every other leak still fails.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2 || size > 65536) return 0;
  static const char* const kHints[] = {"obj", "ply", "stl", "glb", "gltf"};
  const std::string hint = kHints[data[0] % 5];
  try {
    lnss::shapes::TriangleMesh m = lnss::shapes::importMeshFromMemory(
        std::as_bytes(std::span(data + 1, size - 1)), hint, lnss::shapes::MeshImportSettings{},
        "fuzz." + hint);
    if (m.triangles.size() <= 20000) lnss::shapes::checkMesh(m, true, 1.0);
  } catch (const lnss::Error&) {
  }
  return 0;
}
