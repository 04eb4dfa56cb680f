#include "homing/models/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace homing::models {

MaterialClass ClassifyMaterialName(const std::string& name) {
  std::string n(name.size(), ' ');
  std::transform(name.begin(), name.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  auto starts = [&](const char* p) { return n.rfind(p, 0) == 0; };
  if (starts("mli")) return MaterialClass::kMli;
  if (starts("solar")) return MaterialClass::kSolarCell;
  if (starts("metal")) return MaterialClass::kMetal;
  if (starts("white")) return MaterialClass::kWhitePaint;
  if (starts("black")) return MaterialClass::kBlack;
  if (starts("regolith") || starts("rock")) return MaterialClass::kRegolith;
  return MaterialClass::kDiffuse;
}

Material DefaultMaterial(const std::string& name) {
  Material m{name, ClassifyMaterialName(name)};
  switch (m.material_class) {
    case MaterialClass::kDiffuse:
      m.albedo = 0.6f;
      break;
    case MaterialClass::kWhitePaint:
      m.albedo = 0.85f, m.specular = 0.08f, m.shininess = 30.0f;
      break;
    case MaterialClass::kMli:
      m.albedo = 0.45f, m.specular = 0.9f, m.shininess = 200.0f;
      break;
    case MaterialClass::kSolarCell:
      m.albedo = 0.2f, m.specular = 0.5f, m.shininess = 120.0f;  // cells under cover glass: dark, glossy
      break;
    case MaterialClass::kMetal:
      m.albedo = 0.35f, m.specular = 0.6f, m.shininess = 60.0f;
      break;
    case MaterialClass::kBlack:
      m.albedo = 0.04f;
      break;
    case MaterialClass::kRegolith:  // Mars-like: dark, matte, natural low-contrast texture
      m.albedo = 0.25f, m.texture_contrast = 0.45f, m.texture_relief = 0.35f, m.texture_cell_m = 0.16f;
      break;
  }
  return m;
}

std::expected<void, std::string> TriangleMesh::Validate() const {
  if (triangle_material.size() != triangles.size() || triangle_part.size() != triangles.size()) {
    return std::unexpected(fmt::format("{} triangles but {} material and {} part indices", triangles.size(),
                                       triangle_material.size(), triangle_part.size()));
  }
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) return std::unexpected(fmt::format("vertex {} is not finite", i));
  }
  if (!vertex_normals.empty() && vertex_normals.size() != vertices.size()) {
    return std::unexpected(fmt::format("{} vertices but {} vertex normals", vertices.size(), vertex_normals.size()));
  }
  for (std::size_t i = 0; i < vertex_normals.size(); ++i) {
    if (!vertex_normals[i].allFinite() || std::abs(vertex_normals[i].norm() - 1.0f) > 1e-3f) {
      return std::unexpected(fmt::format("vertex normal {} is not a finite unit vector", i));
    }
  }
  const int nv = static_cast<int>(vertices.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& t = triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) {
      return std::unexpected(fmt::format("triangle {} indexes a vertex outside [0, {})", i, nv));
    }
    if (triangle_material[i] < 0 || triangle_material[i] >= static_cast<int>(materials.size())) {
      return std::unexpected(
          fmt::format("triangle {} has material index {} of {}", i, triangle_material[i], materials.size()));
    }
    if (triangle_part[i] < 0 || triangle_part[i] >= static_cast<int>(part_names.size())) {
      return std::unexpected(
          fmt::format("triangle {} has part index {} of {}", i, triangle_part[i], part_names.size()));
    }
  }
  return {};
}

int TriangleMesh::MaterialIndex(const std::string& name) {
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<int>(i);
  }
  materials.push_back(DefaultMaterial(name));
  return static_cast<int>(materials.size()) - 1;
}

int TriangleMesh::PartIndex(const std::string& name) {
  const auto it = std::find(part_names.begin(), part_names.end(), name);
  if (it != part_names.end()) return static_cast<int>(it - part_names.begin());
  part_names.push_back(name);
  return static_cast<int>(part_names.size()) - 1;
}

void TriangleMesh::Append(const TriangleMesh& other, const core::SE3& oMother) {
  const int base = static_cast<int>(vertices.size());
  if ((base == 0 || !vertex_normals.empty()) && !other.vertex_normals.empty()) {
    const Eigen::Matrix3f R = oMother.rotation().cast<float>();
    for (const Vec3f& n : other.vertex_normals) vertex_normals.push_back(R * n);
  } else {
    vertex_normals.clear();
  }
  for (const Vec3f& v : other.vertices) vertices.push_back((oMother * v.cast<double>()).cast<float>());
  for (std::size_t i = 0; i < other.triangles.size(); ++i) {
    triangles.push_back(other.triangles[i] + Eigen::Vector3i::Constant(base));
    const Material& m = other.materials[other.triangle_material[i]];
    int mi = MaterialIndex(m.name);
    materials[mi] = m;
    triangle_material.push_back(mi);
    triangle_part.push_back(PartIndex(other.part_names[other.triangle_part[i]]));
  }
}

std::vector<Vec3f> AreaWeightedVertexNormals(const TriangleMesh& mesh) {
  std::vector<Vec3f> n(mesh.vertices.size(), Vec3f::Zero());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3f& a = mesh.vertices[t[0]];
    const Vec3f area2 = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);  // |.| = twice the area
    for (int k = 0; k < 3; ++k) n[t[k]] += area2;
  }
  for (Vec3f& v : n) v = v.norm() > 0.0f ? Vec3f(v.normalized()) : Vec3f(0, 0, 1);
  return n;
}

Eigen::AlignedBox3f TriangleMesh::Bounds() const {
  Eigen::AlignedBox3f box;
  for (const Vec3f& v : vertices) box.extend(v);
  return box;
}

}  // namespace homing::models
