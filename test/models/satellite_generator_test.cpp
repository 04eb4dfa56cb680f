#include "homing/models/satellite_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "homing/models/ray_scene.hpp"

namespace homing::models {
namespace {

bool HasMaterialClass(const TriangleMesh& m, MaterialClass c) {
  for (const Material& mat : m.materials)
    if (mat.material_class == c) return true;
  return false;
}

TEST(SatelliteGenerator, ASeedGivesTheSameSatelliteEveryTime) {
  const GeneratedSatellite a = GenerateSatellite(17), b = GenerateSatellite(17), c = GenerateSatellite(18);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) EXPECT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
  bool same = a.mesh.vertices.size() == c.mesh.vertices.size();
  for (std::size_t i = 0; same && i < a.mesh.vertices.size(); ++i) same = a.mesh.vertices[i] == c.mesh.vertices[i];
  EXPECT_FALSE(same);  // another seed, another satellite
}

// The tuning split only (seeds below kFirstTestSeed): every layout the generator promises
// occurs, each satellite within the spans and in front of the approach's end.
TEST(SatelliteGenerator, TuningSeedsCoverTheLayoutsWithinTheSpans) {
  std::set<BusShape> buses;
  std::set<int> wing_counts;
  int edge_on = 0, with_dishes = 0, with_adapter = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    ASSERT_LT(seed, kFirstTestSeed);
    const GeneratedSatellite s = GenerateSatellite(seed);
    ASSERT_TRUE(s.mesh.Validate()) << seed;
    const double span = s.mesh.Bounds().sizes().maxCoeff();
    EXPECT_GE(span, 0.35) << seed;
    EXPECT_LE(span, 0.8) << seed;
    EXPECT_NEAR(span, s.design.span_m, 1e-6) << seed;
    // The docking face stays well in front of the approach's final 0.135 m.
    EXPECT_LT(s.design.approach_face_z_m, 0.1) << seed;
    EXPECT_GT(s.design.approach_face_z_m, 0.0) << seed;
    EXPECT_TRUE(HasMaterialClass(s.mesh, MaterialClass::kMli)) << seed;
    EXPECT_TRUE(HasMaterialClass(s.mesh, MaterialClass::kMetal)) << seed;  // the docking ring
    EXPECT_EQ(HasMaterialClass(s.mesh, MaterialClass::kSolarCell), s.design.wings > 0) << seed;
    if (s.design.wings > 0) {
      EXPECT_GE(s.design.panels_per_wing, 1) << seed;
      EXPECT_LE(s.design.panels_per_wing, 6) << seed;
    }
    buses.insert(s.design.bus);
    wing_counts.insert(s.design.wings);
    edge_on += std::abs(s.design.wing_angle_deg - 90.0) < 1e-9 && s.design.wings > 0;
    with_dishes += s.design.dishes > 0;
    with_adapter += s.design.adapter;
  }
  EXPECT_EQ(buses.size(), 4u);
  EXPECT_EQ(wing_counts, (std::set<int>{0, 1, 2, 3, 4}));
  EXPECT_GT(edge_on, 10);
  EXPECT_GT(with_dishes, 50);
  EXPECT_GT(with_adapter, 50);
}

// The docking axis is +z: a ray down it from in front meets the satellite (the bus face
// inside the docking ring) before the approach face's z.
TEST(SatelliteGenerator, TheDockingAxisLooksAtTheBus) {
  for (std::uint64_t seed : {3, 41, 97}) {
    const GeneratedSatellite s = GenerateSatellite(seed);
    auto scene = RayScene::Create();
    ASSERT_TRUE(scene);
    ASSERT_TRUE(scene->AddObject(std::make_shared<const TriangleMesh>(s.mesh), core::SE3()));
    scene->Commit();
    const auto hit = scene->Intersect(Vec3f(0, 0, 1), Vec3f(0, 0, -1), 0.0f, 10.0f);
    ASSERT_TRUE(hit.has_value()) << seed;
    EXPECT_NEAR(1.0 - hit->t, s.design.bus_half_z_m, 1e-5) << seed;
    EXPECT_LE(1.0 - hit->t, s.design.approach_face_z_m + 1e-6) << seed;
  }
}

}  // namespace
}  // namespace homing::models
