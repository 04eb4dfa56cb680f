#include "homing/models/mesh_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "flat_index.hpp"
#include "homing/core/atomic_file.hpp"

namespace homing::models {
namespace {

core::InputError Error(const std::filesystem::path& p, std::string msg) {
  return core::InputError{p, 0, 0, "", std::move(msg)};
}

// The file's own optics where it gives them (OBJ/MTL Kd, Ks, Ns; glTF base colour): the
// albedo is the diffuse colour's luminance (the renderer is monochrome), the specular
// reflectance the mean of Ks; the class (MLI, solar cell, ...) still comes from the name.
void ReadOptics(const aiMaterial& am, Material& m) {
  aiColor3D c;
  if (am.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS)
    m.albedo = std::clamp(0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b, 0.0f, 1.0f);
  if (am.Get(AI_MATKEY_COLOR_SPECULAR, c) == AI_SUCCESS) m.specular = std::clamp((c.r + c.g + c.b) / 3.0f, 0.0f, 1.0f);
  float ns = 0.0f;
  if (am.Get(AI_MATKEY_SHININESS, ns) == AI_SUCCESS && ns > 0.0f) m.shininess = std::min(ns, 10000.0f);
}

int AddMaterial(const aiScene& scene, unsigned index, TriangleMesh& out) {
  if (index >= scene.mNumMaterials) return out.MaterialIndex("default");
  const aiMaterial& am = *scene.mMaterials[index];
  aiString name;
  am.Get(AI_MATKEY_NAME, name);
  const std::string n = name.length > 0 ? name.C_Str() : "default";
  const std::size_t before = out.materials.size();
  const int mi = out.MaterialIndex(n);
  if (out.materials.size() > before) ReadOptics(am, out.materials[mi]);
  return mi;
}

// A corner's position as bits: the key of the exact-position join below.
std::array<std::uint32_t, 3> PositionBits(const aiVector3D& p) {
  static_assert(sizeof(aiVector3D) == 12, "assimp built with float positions");
  std::array<std::uint32_t, 3> bits;
  std::memcpy(bits.data(), &p, sizeof(bits));
  return bits;
}

void AddNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale, TriangleMesh& out) {
  const aiMatrix4x4 M = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    std::string part = node.mName.length > 0 ? node.mName.C_Str() : mesh.mName.C_Str();
    if (part.empty()) part = fmt::format("mesh_{}", node.mMeshes[k]);
    const int mi = AddMaterial(scene, mesh.mMaterialIndex, out);
    const int pi = out.PartIndex(part);
    // One vertex per exact position, first come first kept (a file repeats a shared corner per
    // face, as the OBJ and STL importers hand it over): assimp's JoinIdenticalVertices did this
    // at several times the cost of the whole import on a 10^6-triangle mesh.
    FlatIndex<std::array<std::uint32_t, 3>> at_position(mesh.mNumVertices / 4);  // grows as needed
    std::vector<int> index(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const auto [id, inserted] =
          at_position.Emplace(PositionBits(mesh.mVertices[v]), static_cast<int>(out.vertices.size()));
      index[v] = id;
      if (!inserted) continue;
      const aiVector3D p = M * mesh.mVertices[v];
      out.vertices.emplace_back(float(p.x * scale), float(p.y * scale), float(p.z * scale));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      // An index past the mesh's vertices stays out of range: TriangleMesh::Validate refuses it.
      auto at = [&](unsigned i) { return i < mesh.mNumVertices ? index[i] : -1; };
      out.triangles.emplace_back(at(face.mIndices[0]), at(face.mIndices[1]), at(face.mIndices[2]));
      out.triangle_material.push_back(mi);
      out.triangle_part.push_back(pi);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) AddNode(scene, *node.mChildren[c], M, scale, out);
}

}  // namespace

std::expected<TriangleMesh, core::InputError> LoadMesh(const std::filesystem::path& path,
                                                       const MeshLoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::unexpected(Error(path, "mesh file does not exist"));
  if (!(options.scale_to_m > 0.0)) return std::unexpected(Error(path, "scale_to_m must be positive"));
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    return std::unexpected(Error(path, fmt::format("cannot import mesh: {}", importer.GetErrorString())));
  }
  TriangleMesh mesh;
  AddNode(*scene, *scene->mRootNode, aiMatrix4x4(), options.scale_to_m, mesh);
  if (mesh.empty()) return std::unexpected(Error(path, "mesh has no triangles"));
  if (auto ok = mesh.Validate(); !ok) return std::unexpected(Error(path, ok.error()));
  return mesh;
}

std::expected<void, std::string> WriteObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  if (auto ok = mesh.Validate(); !ok) return std::unexpected(fmt::format("{}: {}", path.string(), ok.error()));
  const std::filesystem::path mtl = std::filesystem::path(path).replace_extension(".mtl");
  std::string m =
      "# homing materials: the name's prefix selects the class (MLI, solar cell, ...), Kd Ks Ns the optics\n";
  for (const Material& mat : mesh.materials) {
    m += fmt::format("newmtl {}\nKd {:.3f} {:.3f} {:.3f}\nKs {:.3f} {:.3f} {:.3f}\nNs {:.1f}\n\n", mat.name, mat.albedo,
                     mat.albedo, mat.albedo, mat.specular, mat.specular, mat.specular, mat.shininess);
  }
  std::string o = fmt::format("# homing mesh, metres\nmtllib {}\n", mtl.filename().string());
  for (const Vec3f& v : mesh.vertices) o += fmt::format("v {:.6f} {:.6f} {:.6f}\n", v.x(), v.y(), v.z());
  int part = -1, material = -1;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (mesh.triangle_part[i] != part) {
      part = mesh.triangle_part[i];
      o += fmt::format("g {}\n", mesh.part_names[part]);
      material = -1;
    }
    if (mesh.triangle_material[i] != material) {
      material = mesh.triangle_material[i];
      o += fmt::format("usemtl {}\n", mesh.materials[material].name);
    }
    const auto& t = mesh.triangles[i];
    o += fmt::format("f {} {} {}\n", t.x() + 1, t.y() + 1, t.z() + 1);
  }
  if (auto ok = core::WriteFileAtomically(mtl, m); !ok) return ok;
  return core::WriteFileAtomically(path, o);
}

}  // namespace homing::models
