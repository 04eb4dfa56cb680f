// The parametric mock-up: dimensions at 1/50 scale, line models consistent with the
// mesh (every model segment lies on the mesh surface), and the seed 004 scaling.
#include <gtest/gtest.h>

#include "homing/models/ray_scene.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/space_scaling.hpp"

namespace homing::models {
namespace {

TEST(Satellite, MeshHasEveryPartAtMockupScale) {
  const SatelliteParams p;
  const TriangleMesh m = BuildSatelliteMesh(p);
  ASSERT_TRUE(m.Validate());
  const auto box = m.Bounds();
  // Wing span ~ 2 * (bus/2 + yoke + 5 panels): about 0.6 m, i.e. ~30 m in space.
  EXPECT_NEAR(box.sizes().y(), 2 * (p.bus_size_m.y() / 2 + p.yoke_length_m + 5 * p.panel_length_m + 4 * p.panel_gap_m), 1e-6);
  EXPECT_GT(box.sizes().y() * 50.0, 25.0);
  EXPECT_LT(box.sizes().y() * 50.0, 40.0);
  for (const char* part : {"bus", "docking_ring", "reflector_0", "reflector_3", "wing_-y_panel_4", "wing_+y_yoke"}) {
    EXPECT_NE(std::find(m.part_names.begin(), m.part_names.end(), part), m.part_names.end()) << part;
  }
}

TEST(Satellite, LineModelSegmentsLieOnTheMeshSurface) {
  const SatelliteParams p;
  auto scene = RayScene::Create();
  ASSERT_TRUE(scene);
  ASSERT_TRUE(scene->AddObject(std::make_shared<const TriangleMesh>(BuildSatelliteMesh(p)), core::SE3()));
  scene->Commit();
  for (const LineModel& model : {BuildSatelliteFarModel(p), BuildSatelliteNearModel(p), BuildSatelliteDetailedModel(p)}) {
    for (const auto& [a, b] : model.Segments()) {
      for (double s : {0.1, 0.5, 0.9}) {
        const core::Vec3 q = a + s * (b - a);
        // A point on the surface is within 1.5 mm (the panel half-thickness) of a hit along some axis.
        double best = 1e9;
        for (int axis = 0; axis < 3; ++axis) {
          for (float sign : {1.0f, -1.0f}) {
            Vec3f d = Vec3f::Zero();
            d[axis] = sign;
            const Vec3f o = q.cast<float>() - 0.01f * d;
            if (const auto hit = scene->Intersect(o, d, 0.0f, 0.02f)) best = std::min(best, std::abs(hit->t - 0.01));
          }
        }
        EXPECT_LT(best, 1.5e-3) << "segment point " << q.transpose();
      }
    }
  }
  EXPECT_EQ(BuildSatelliteFarModel(p).faces.size(), 6u + 2u);
  EXPECT_EQ(BuildSatelliteDetailedModel(p).faces.size(), 6u + 2u * p.panels_per_wing);
  EXPECT_EQ(BuildSatelliteNearModel(p).circles.size(), 2u + 4u);
}

TEST(SpaceScaling, Seed004Figure5) {
  const SpaceScaling s;
  EXPECT_NEAR(s.ToSpaceDistance(1.56), 650.0, 10.0);  // seed: 1.56 m <-> 642 m
  EXPECT_NEAR(s.ToSpaceDistance(0.62), 258.0, 5.0);   // 0.62 m <-> 255 m
  EXPECT_NEAR(s.ToSpaceDistance(0.135), 56.0, 1.0);   // 0.135 m <-> 56 m
  EXPECT_NEAR(s.ToSpaceSpeed(0.015), 0.40, 0.02);     // 0.015 m/s at 15 Hz <-> 0.40 m/s at 1 Hz
  // A 640 px flight camera with 5 deg FoV has f = 7331 px; the lab camera keeping image
  // sizes equal at 1/50 scale and ratio 0.0024 has f = 880 px (about 40 deg FoV).
  EXPECT_NEAR(s.LabFocalPx(640), 879.7, 0.5);
}

}  // namespace
}  // namespace homing::models
