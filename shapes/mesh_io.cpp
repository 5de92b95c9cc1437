#include "lnss/shapes/mesh_io.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <assimp/BaseImporter.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string_view>
#include <algorithm>
#include <map>
#include <memory>

#include "lnss/core/error.hpp"
#include "lnss/core/text.hpp"

namespace lnss::shapes {
namespace {

//! A file extension in lower case without its leading dot (".OBJ" -> "obj").
std::string bareExtension(std::string_view ext) {
  std::string e = text::lower(ext);
  if (!e.empty() && e.front() == '.') e.erase(0, 1);
  return e;
}

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices;

//! Reads without post-processing (assimp's data-structure validation only), checks the raw faces
//! ourselves, then triangulates: assimp 5.2.5's Triangulate step aborts (ai_assert) on some
//! malformed faces (found by fuzz_mesh_import on an OFF file), so it only sees validated meshes.
const aiScene* readValidated(Assimp::Importer& importer, const aiScene* raw, const std::string& name) {
  if (raw == nullptr) {
    throw InputError(name, 0, "file", "a mesh file assimp can read", importer.GetErrorString());
  }
  for (unsigned i = 0; i < raw->mNumMeshes; ++i) {
    const aiMesh* m = raw->mMeshes[i];
    if (m == nullptr || m->mVertices == nullptr) {
      throw InputError(name, 0, "mesh", "meshes with vertices", "mesh " + std::to_string(i));
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices < 3 || face.mIndices == nullptr) {
        throw InputError(name, 0, "faces", "polygons of 3 or more vertices",
                         "face " + std::to_string(f) + " of mesh " + std::to_string(i) + " has " +
                             std::to_string(face.mNumIndices) + " (points and lines are refused)");
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= m->mNumVertices) {
          throw InputError(name, 0, "faces", "vertex indices within the mesh",
                           "face " + std::to_string(f) + " uses vertex " +
                               std::to_string(face.mIndices[k]) + " of " +
                               std::to_string(m->mNumVertices));
        }
      }
    }
  }
  const aiScene* scene = importer.ApplyPostProcessing(kImportFlags);
  if (scene == nullptr) {
    throw InputError(name, 0, "file", "a mesh assimp can triangulate", importer.GetErrorString());
  }
  return scene;
}

//! The formats the toolkit accepts (assimp reads more, but e.g. its OFF importer allocates
//! whatever vertex count a malformed header declares: found by fuzz_mesh_import).
void checkFormat(std::string ext, const std::string& name) {
  ext = bareExtension(ext);
  for (const char* ok : {"obj", "ply", "stl", "gltf", "glb"}) {
    if (ext == ok) return;
  }
  throw InputError(name, 0, "format", "one of obj, ply, stl, gltf, glb", "got '" + ext + "'");
}

//! PLY header pre-check: assimp 5.2.5 loops forever on some malformed PLY headers (found by
//! fuzz_mesh_import: a control character inside a 'property' line, no end_header), so the header
//! must be "ply", then only format/element/property/comment/obj_info lines of printable words
//! separated by single spaces, then end_header, before assimp sees the file.
void checkPlyHeader(std::string_view head, const std::string& name) {
  auto bad = [&](const std::string& why) {
    throw InputError(name, 0, "PLY header", "ply / format / element / property ... / end_header", why);
  };
  std::size_t pos = 0, line_no = 0;
  while (true) {
    const std::size_t end = head.find('\n', pos);
    if (end == std::string_view::npos) bad("no end_header in the first " + std::to_string(head.size()) + " bytes");
    std::string_view line = head.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    for (char c : line) {
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
        bad("a control or non-ASCII byte on header line " + std::to_string(line_no));
      }
    }
    if (line_no == 1) {
      if (line != "ply") bad("the first line is not 'ply'");
      continue;
    }
    if (line == "end_header") return;
    const std::string_view word = line.substr(0, line.find(' '));
    if (word == "comment" || word == "obj_info") continue;
    if (word != "format" && word != "element" && word != "property") {
      bad("unknown header keyword '" + std::string(word) + "' on line " + std::to_string(line_no));
    }
    if (line.find("  ") != std::string_view::npos || line.back() == ' ') {
      bad("irregular spacing on header line " + std::to_string(line_no));
    }
  }
}

//! The content must look like the declared format: assimp falls back to sniffing other importers
//! when the declared one declines the data (a PLY text declared "glb" reached the PLY parser's
//! infinite loop in fuzz_mesh_import), so nothing is left for it to guess.
void checkSignature(std::string_view head, std::size_t total_bytes, std::string ext,
                    const std::string& name) {
  ext = bareExtension(ext);
  auto refuseContent = [&](const std::string& expected) {
    throw InputError(name, 0, "format", "content matching the declared format '" + ext + "'",
                     "expected " + expected);
  };
  const bool ply_magic = head.substr(0, 3) == "ply";
  if (ext == "ply") {
    if (!ply_magic) refuseContent("a file starting with 'ply'");
    checkPlyHeader(head, name);
  } else if (ply_magic) {
    refuseContent("not a PLY file");
  } else if (ext == "glb") {
    if (head.substr(0, 4) != "glTF") refuseContent("the binary glTF magic 'glTF'");
  } else if (ext == "gltf") {
    const std::size_t first = head.find_first_not_of(" \t\r\n");
    if (first == std::string_view::npos || head[first] != '{') refuseContent("a JSON object");
  } else if (ext == "stl") {
    bool binary = false;
    if (head.size() >= 84) {
      std::uint32_t n = 0;
      std::memcpy(&n, head.data() + 80, 4);  // little-endian facet count
      binary = total_bytes == 84 + 50 * std::uint64_t{n};
    }
    if (!binary && head.substr(0, 5) != "solid") refuseContent("ASCII 'solid' or binary 84 + 50 n bytes");
  }
}

//! Leaves only the importers that declare `ext`: assimp otherwise tries every other importer
//! by content when the declared one declines the data, which widens the attack surface to all
//! of its ~40 parsers.
void restrictImporters(Assimp::Importer& importer, std::string ext) {
  ext = bareExtension(ext);
  std::vector<Assimp::BaseImporter*> drop;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    const aiImporterDesc* d = importer.GetImporterInfo(i);
    bool keep = false;
    if (d != nullptr && d->mFileExtensions != nullptr) {
      std::string list = d->mFileExtensions;
      list = text::lower(list);
      std::size_t pos = 0;
      while (pos < list.size()) {
        const std::size_t end = std::min(list.find(' ', pos), list.size());
        if (list.compare(pos, end - pos, ext) == 0) keep = true;
        pos = end + 1;
      }
    }
    if (!keep) drop.push_back(importer.GetImporter(i));
  }
  for (Assimp::BaseImporter* imp : drop) {
    if (imp != nullptr && importer.UnregisterLoader(imp) == AI_SUCCESS) delete imp;
  }
}

void checkSettings(const MeshImportSettings& s, const std::string& name) {
  if (!(s.unit_m > 0.0) || !std::isfinite(s.unit_m)) {
    throw InputError(name, 0, "unit_m", "a finite positive number of metres per file unit");
  }
  const Eigen::Matrix3d e = s.file_to_body.transpose() * s.file_to_body - Eigen::Matrix3d::Identity();
  if (!s.file_to_body.allFinite() || e.cwiseAbs().maxCoeff() > 1e-9 ||
      std::abs(s.file_to_body.determinant() - 1.0) > 1e-9) {
    throw InputError(name, 0, "file_to_body", "a proper rotation matrix (orthonormal, det +1)");
  }
}

TriangleMesh fromScene(const aiScene* scene, const MeshImportSettings& s, const std::string& name) {
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw InputError(name, 0, "file", "a mesh file assimp can read");
  }
  TriangleMesh out;
  out.name = name;
  out.frame = s.frame;
  std::map<std::array<double, 3>, std::uint32_t> weld;
  // Depth-first over the node graph, accumulating transforms (depth bounded: cyclic graphs).
  struct Item {
    const aiNode* node;
    aiMatrix4x4 m;
    int depth;
  };
  std::vector<Item> stack{{scene->mRootNode, scene->mRootNode->mTransformation, 0}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (it.depth > 64) throw InputError(name, 0, "node graph", "a scene graph at most 64 deep");
    for (unsigned k = 0; k < it.node->mNumMeshes; ++k) {
      const unsigned mi = it.node->mMeshes[k];
      if (mi >= scene->mNumMeshes) throw InputError(name, 0, "mesh index", "a valid mesh index");
      const aiMesh* mesh = scene->mMeshes[mi];
      std::vector<std::uint32_t> local(mesh->mNumVertices);
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D p = it.m * mesh->mVertices[v];
        const Eigen::Vector3d x = s.file_to_body * Eigen::Vector3d(p.x, p.y, p.z) * s.unit_m;
        auto [pos, fresh] = weld.try_emplace({x.x(), x.y(), x.z()},
                                              static_cast<std::uint32_t>(out.vertices_m.size()));
        if (fresh) out.vertices_m.push_back(x);
        local[v] = pos->second;
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) {
          throw InputError(name, 0, "faces", "triangles or polygons only",
                           "a point or line primitive (" + std::to_string(face.mNumIndices) +
                               " indices) in mesh " + std::to_string(mi));
        }
        std::array<std::uint32_t, 3> t{};
        for (int c = 0; c < 3; ++c) {
          if (face.mIndices[c] >= mesh->mNumVertices) {
            throw InputError(name, 0, "faces", "vertex indices within the mesh");
          }
          t[c] = local[face.mIndices[c]];
        }
        out.triangles.push_back(t);
      }
    }
    for (unsigned c = 0; c < it.node->mNumChildren; ++c) {
      const aiNode* child = it.node->mChildren[c];
      if (child != nullptr) stack.push_back({child, it.m * child->mTransformation, it.depth + 1});
    }
  }
  if (out.triangles.empty()) throw InputError(name, 0, "faces", "at least one triangle", "none found");
  return out;
}

}  // namespace

TriangleMesh importMesh(const std::filesystem::path& file, const MeshImportSettings& settings) {
  const std::string name = file.string();
  checkSettings(settings, name);
  checkFormat(file.extension().string(), name);
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(name, 0, "file", "a readable mesh file");
    std::string head(65536, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    std::error_code ec;
    const auto total = std::filesystem::file_size(file, ec);
    checkSignature(head, ec ? head.size() : static_cast<std::size_t>(total), file.extension().string(), name);
  }
  Assimp::Importer importer;
  restrictImporters(importer, file.extension().string());
  const aiScene* raw = importer.ReadFile(name, aiProcess_ValidateDataStructure);
  return fromScene(readValidated(importer, raw, name), settings, name);
}

TriangleMesh importMeshFromMemory(std::span<const std::byte> data, const std::string& format_hint,
                                  const MeshImportSettings& settings, const std::string& name) {
  checkSettings(settings, name);
  checkFormat(format_hint, name);
  if (data.empty()) throw InputError(name, 0, "file", "a non-empty mesh file");
  checkSignature(std::string_view(reinterpret_cast<const char*>(data.data()),
                                  std::min<std::size_t>(data.size(), 65536)),
                 data.size(), format_hint, name);
  Assimp::Importer importer;
  restrictImporters(importer, format_hint);
  const aiScene* raw = importer.ReadFileFromMemory(data.data(), data.size(),
                                                   aiProcess_ValidateDataStructure,
                                                   format_hint.c_str());
  return fromScene(readValidated(importer, raw, name), settings, name);
}

void exportMesh(const TriangleMesh& mesh, const std::filesystem::path& file, const std::string& format) {
  if (mesh.triangles.empty()) throw InputError(mesh.name, 0, "triangles", "a non-empty mesh to export");
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh*[1]{new aiMesh()};
  scene.mNumMeshes = 1;
  aiMesh* m = scene.mMeshes[0];
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(mesh.vertices_m.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    const Eigen::Vector3d& v = mesh.vertices_m[i];
    m->mVertices[i] = aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()),
                                 static_cast<ai_real>(v.z()));
  }
  m->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3]{mesh.triangles[f][0], mesh.triangles[f][1],
                                            mesh.triangles[f][2]};
  }
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format, file.string()) != AI_SUCCESS) {
    throw InputError(file.string(), 0, "format", "an assimp export format id (ply, plyb, obj)",
                     exporter.GetErrorString());
  }
}

}  // namespace lnss::shapes
