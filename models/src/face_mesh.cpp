#include "homing/models/face_mesh.hpp"

namespace homing::models {

TriangleMesh MeshFromFaces(const LineModel& model, const std::string& material) {
  TriangleMesh mesh;
  const int mat = mesh.MaterialIndex(material);
  for (const auto& p : model.points) mesh.vertices.push_back(p.cast<float>());
  for (const auto& f : model.faces) {
    if (f.points.size() < 3) continue;
    const int part = mesh.PartIndex(f.name.empty() ? "face" : f.name);
    for (std::size_t i = 1; i + 1 < f.points.size(); ++i) {
      mesh.triangles.emplace_back(f.points[0], f.points[i], f.points[i + 1]);
      mesh.triangle_material.push_back(mat);
      mesh.triangle_part.push_back(part);
    }
  }
  return mesh;
}

}  // namespace homing::models
