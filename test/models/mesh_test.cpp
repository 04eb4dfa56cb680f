// Mesh loading through assimp (OBJ+MTL, STL, PLY, glTF), the OBJ writer, and vertex
// normals for smooth shading.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "homing/core/atomic_file.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/terrain.hpp"

#include "test_dir.hpp"

namespace homing::models {
namespace {

using core::Vec3;

std::filesystem::path MeshTemp(const std::string& name) {
  static const testutil::TestDir dir("mesh");  // removed when the test process exits
  return dir / name;
}

double Area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    a += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  }
  return a;
}

TEST(Mesh, ObjRoundTripKeepsGeometryPartsAndMaterials) {
  const TriangleMesh sat = BuildSatelliteMesh(SatelliteParams{});
  ASSERT_TRUE(sat.Validate());
  const auto path = MeshTemp("sat.obj");
  ASSERT_TRUE(WriteObj(path, sat));
  const auto back = LoadMesh(path);
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_EQ(back->triangles.size(), sat.triangles.size());
  EXPECT_NEAR(Area(*back), Area(sat), 1e-6 * Area(sat));
  EXPECT_TRUE(back->Bounds().isApprox(sat.Bounds(), 1e-5f));
  for (const char* part : {"bus", "docking_ring", "reflector_0", "wing_+y_panel_0"}) {
    EXPECT_NE(std::find(back->part_names.begin(), back->part_names.end(), part), back->part_names.end()) << part;
  }
  bool has_mli = false;
  for (const auto& m : back->materials) has_mli |= m.material_class == MaterialClass::kMli;
  EXPECT_TRUE(has_mli);
}

TEST(Mesh, LoadsStlAndPlyWithScale) {
  const auto stl = MeshTemp("tri.stl");
  ASSERT_TRUE(core::WriteFileAtomically(stl,
                                        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1000 0 0\n"
                                        "vertex 0 1000 0\nendloop\nendfacet\nendsolid t\n"));
  const auto m = LoadMesh(stl, {0.001});
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->triangles.size(), 1u);
  EXPECT_NEAR(Area(*m), 0.5, 1e-9);
  const auto ply = MeshTemp("quad.ply");
  ASSERT_TRUE(core::WriteFileAtomically(ply,
                                        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                        "end_header\n0 0 0\n2 0 0\n2 1 0\n0 1 0\n4 0 1 2 3\n"));
  const auto q = LoadMesh(ply);
  ASSERT_TRUE(q) << q.error().ToString();
  EXPECT_EQ(q->triangles.size(), 2u);  // the quad is triangulated
  EXPECT_NEAR(Area(*q), 2.0, 1e-9);
}

TEST(Mesh, LoadsGltf) {
  // A one-triangle glTF with an embedded base64 buffer (3 float3 positions, 3 uint16 indices).
  const auto path = MeshTemp("tri.gltf");
  ASSERT_TRUE(core::WriteFileAtomically(
      path,
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0,"name":"panel"}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":1},"indices":0}]}],)"
      R"("buffers":[{"uri":"data:application/octet-stream;base64,AAABAAIAAAAAAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAAAAAACAPwAAAAA=","byteLength":44}],)"
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":6,"target":34963},{"buffer":0,"byteOffset":8,"byteLength":36,"target":34962}],)"
      R"("accessors":[{"bufferView":0,"byteOffset":0,"componentType":5123,"count":3,"type":"SCALAR","max":[2],"min":[0]},)"
      R"({"bufferView":1,"byteOffset":0,"componentType":5126,"count":3,"type":"VEC3","max":[1,1,0],"min":[0,0,0]}]})"));
  const auto m = LoadMesh(path);
  ASSERT_TRUE(m) << m.error().ToString();
  EXPECT_EQ(m->triangles.size(), 1u);
  EXPECT_NEAR(Area(*m), 0.5, 1e-6);
}

TEST(Mesh, MissingEmptyAndBrokenFilesAreClearErrors) {
  const auto missing = LoadMesh(MeshTemp("nope.obj"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().ToString().find("nope.obj"), std::string::npos);
  EXPECT_NE(missing.error().message.find("does not exist"), std::string::npos);
  const auto empty = MeshTemp("empty.obj");
  ASSERT_TRUE(core::WriteFileAtomically(empty, "# nothing\nv 0 0 0\n"));
  const auto e = LoadMesh(empty);
  ASSERT_FALSE(e);
  const auto junk = MeshTemp("junk.ply");
  ASSERT_TRUE(core::WriteFileAtomically(junk, "ply\nthis is not a ply file\n"));
  EXPECT_FALSE(LoadMesh(junk));
}

TEST(Mesh, ValidateNamesTheDefect) {
  TriangleMesh m = BuildCubeMesh(1.0);
  m.triangles[3].x() = 99;
  EXPECT_NE(m.Validate().error().find("triangle 3"), std::string::npos);
  m = BuildCubeMesh(1.0);
  m.vertices[2].y() = std::nanf("");
  EXPECT_NE(m.Validate().error().find("vertex 2"), std::string::npos);
}

TEST(Mesh, AreaWeightedVertexNormalsOfASphereAreRadial) {
  RockParams sphere;
  sphere.radii_m = Vec3(0.3, 0.3, 0.3), sphere.bumpiness = 0.0, sphere.subdivisions = 3;
  const TriangleMesh m = BuildRockMesh(sphere);
  ASSERT_EQ(m.vertex_normals.size(), m.vertices.size());
  auto deg = [](const Vec3f& a, const Vec3f& b) { return std::acos(std::min(1.0f, a.dot(b))) * 180.0 / M_PI; };
  double vertex_deg = 0.0, face_deg = 0.0;  // worst angle to the radial direction at a corner
  for (const Eigen::Vector3i& t : m.triangles) {
    const Vec3f& a = m.vertices[t[0]];
    const Vec3f face = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).normalized();
    for (int k = 0; k < 3; ++k) {
      const Vec3f radial = m.vertices[t[k]].normalized();
      vertex_deg = std::max(vertex_deg, deg(m.vertex_normals[t[k]], radial));
      face_deg = std::max(face_deg, deg(face, radial));
    }
  }
  EXPECT_LT(vertex_deg, 1.0);
  EXPECT_GT(face_deg, 4.0 * vertex_deg);
  EXPECT_TRUE(m.Validate());
}

TEST(Mesh, AppendKeepsVertexNormalsOnlyWhenBothHaveThem) {
  const TriangleMesh rock = BuildRockMesh({});
  TriangleMesh both;
  both.Append(rock, core::SE3::FromThetaU(Vec3(1, 0, 0), Vec3(0, 0, M_PI / 2)));
  ASSERT_EQ(both.vertex_normals.size(), rock.vertices.size());
  EXPECT_LT(
      (both.vertex_normals[5] - Eigen::AngleAxisf(float(M_PI / 2), Vec3f::UnitZ()) * rock.vertex_normals[5]).norm(),
      1e-6f);  // rotated with the vertices
  both.Append(rock, core::SE3());
  EXPECT_EQ(both.vertex_normals.size(), 2 * rock.vertices.size());
  EXPECT_TRUE(both.Validate());
  both.Append(BuildCubeMesh(0.1), core::SE3());  // a flat part: the whole mesh flat
  EXPECT_TRUE(both.vertex_normals.empty());
  TriangleMesh bad = rock;
  bad.vertex_normals.pop_back();
  EXPECT_NE(bad.Validate().error().find("vertex normals"), std::string::npos);
  bad = rock;
  bad.vertex_normals[7] *= 2.0f;
  EXPECT_NE(bad.Validate().error().find("vertex normal 7"), std::string::npos);
}

TEST(Mesh, MaterialClassesFromNames) {
  EXPECT_EQ(ClassifyMaterialName("MLI_gold"), MaterialClass::kMli);
  EXPECT_EQ(ClassifyMaterialName("solar_cell"), MaterialClass::kSolarCell);
  EXPECT_EQ(ClassifyMaterialName("metal_ring"), MaterialClass::kMetal);
  EXPECT_EQ(ClassifyMaterialName("white_radiator"), MaterialClass::kWhitePaint);
  EXPECT_EQ(ClassifyMaterialName("paint"), MaterialClass::kDiffuse);
}

}  // namespace
}  // namespace homing::models
