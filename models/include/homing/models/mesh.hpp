#pragma once
// homing's triangle mesh: metres, the object's own frame (for the satellite mock-up:
// origin at the bus centre, +z out of the approach face with the docking ring, solar
// wings along +-y). Materials are named; the renderer maps a material's class (from its
// name) to optical properties. Every triangle belongs to a named part, which is what the
// renderer's id mask reports.
#include <expected>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "homing/core/se3.hpp"

namespace homing::models {

using Vec3f = Eigen::Vector3f;

enum class MaterialClass {
  kDiffuse,     // matte paint
  kWhitePaint,  // radiators, reflector backs: bright, slightly glossy
  kMli,         // crinkled thermal blanket film: perturbed normals, strong glints
  kSolarCell,   // dark and glossy
  kMetal,       // bare metal (rings, booms): specular
  kBlack,       // black paint, baffles
  kRegolith,    // terrain and rock: low-contrast procedural albedo and relief (rover world)
};

// Class from a material name's prefix: mli*, solar*, metal*, white*, black*, regolith* or
// rock*, else diffuse.
MaterialClass ClassifyMaterialName(const std::string& name);

struct Material {
  std::string name;
  MaterialClass material_class = MaterialClass::kDiffuse;
  float albedo = 0.6f;      // diffuse reflectance in [0, 1]
  float specular = 0.0f;    // specular reflectance in [0, 1]
  float shininess = 20.0f;  // Blinn-Phong exponent
  // Procedural texture fixed to the object (multi-octave value noise): the albedo varies
  // by +-texture_contrast (relative), the shading normal by texture_relief; the coarsest
  // octave's cell is texture_cell_m, each next one half of it. 0 contrast: untextured.
  float texture_contrast = 0.0f;
  float texture_relief = 0.0f;
  float texture_cell_m = 0.16f;
  int texture_seed = 0;  // decorrelates the pattern of two materials
};
// Default optical properties of a class (used when a mesh file gives only a name).
Material DefaultMaterial(const std::string& name);

struct TriangleMesh {
  std::vector<Vec3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> triangle_material;  // index into materials, one per triangle
  std::vector<int> triangle_part;      // index into part_names, one per triangle
  std::vector<Material> materials;
  std::vector<std::string> part_names;
  // One unit normal per vertex for smooth (interpolated) shading of a surface the mesh
  // only approximates (terrain, rocks); empty: flat shading by the faces' own normals
  // (machined parts such as a satellite's, whose creases are real).
  std::vector<Vec3f> vertex_normals;

  // Empty on success; names the first defect (index out of range, NaN vertex, ...).
  std::expected<void, std::string> Validate() const;
  bool empty() const { return triangles.empty(); }

  // Index of a material or part by name, added if absent.
  int MaterialIndex(const std::string& name);
  int PartIndex(const std::string& name);
  // Appends another mesh transformed by oMother (its frame in this mesh's frame). Vertex
  // normals stay only if both meshes have them (one flat part makes the whole mesh flat).
  void Append(const TriangleMesh& other, const core::SE3& oMother);
  // Axis-aligned bounds.
  Eigen::AlignedBox3f Bounds() const;
};

// The area-weighted mean of the faces' normals at each vertex (faces wound
// counter-clockwise seen from outside), for TriangleMesh::vertex_normals.
std::vector<Vec3f> AreaWeightedVertexNormals(const TriangleMesh& mesh);

}  // namespace homing::models
