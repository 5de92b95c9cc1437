// lnss/shapes/mesh_io.hpp — body meshes from files any assimp importer reads (OBJ, PLY, STL,
// glTF/GLB...), in a declared body-fixed frame and length unit; export to PLY/OBJ.
//
// Concept: the file's numbers are not trusted to be metres or body-fixed: the caller declares the
// unit (metres per file unit) and the axes (a rotation from file axes to body axes, e.g. the
// glTF Y-up convention). Import applies only aiProcess_Triangulate and
// aiProcess_JoinIdenticalVertices, the node transforms of the scene graph, and welds vertices at
// bit-identical positions across sub-meshes (formats split them per normal/UV, e.g. STL per
// facet); nothing else is fixed silently: run checkMesh on the result. Point/line primitives are
// refused (InputError), as is a scene without triangles. Formats: obj, ply, stl, gltf, glb only
// (by extension or hint; others are refused: assimp's OFF importer, for one, allocates whatever a
// malformed header declares). Faces are validated before assimp's Triangulate step, which
// aborts on some malformed faces in assimp 5.2.5, and a PLY header is pre-checked (strict
// keywords, printable ASCII, end_header within 64 KiB) because its parser can loop forever. The
// content must match the declared format (glb magic, gltf JSON, ply magic, stl 'solid' or binary
// size), and only assimp's importers for the declared format are registered: it would otherwise
// sniff every other importer when the declared one declines the data.
//
// Precision: assimp stores coordinates as float (ai_real), so imported and exported vertices are
// quantised to 2^-24 of their magnitude: ~0.1 m at the lunar radius, ~0.4 m at the Earth's.
//
//   MeshImportSettings s{.unit_m = units::kKilometre, .frame = FrameId::MoonME};
//   TriangleMesh moon = importMesh("moon_km.obj", s);
//   MeshReport r = checkMesh(moon, true, constants::kMoonMeanRadius_m);
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

#include "lnss/shapes/mesh.hpp"

namespace lnss::shapes {

struct MeshImportSettings {
  double unit_m = 1.0;                                         //!< [m per file unit]
  FrameId frame = FrameId::MoonME;                             //!< the body-fixed frame declared
  Eigen::Matrix3d file_to_body = Eigen::Matrix3d::Identity();  //!< x_body = R · x_file (rotation)
};

TriangleMesh importMesh(const std::filesystem::path& file, const MeshImportSettings& settings);
//! From memory; format_hint is an extension without dot ("obj", "ply", "stl", "gltf", "glb").
TriangleMesh importMeshFromMemory(std::span<const std::byte> data, const std::string& format_hint,
                                  const MeshImportSettings& settings, const std::string& name = "memory");

//! Writes the mesh in metres; format "ply" (binary little-endian), "plyb" or "obj" (assimp ids).
void exportMesh(const TriangleMesh& mesh, const std::filesystem::path& file,
                const std::string& format = "ply");

}  // namespace lnss::shapes
