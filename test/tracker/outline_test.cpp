// The silhouette modality: a near-black solar wing against black space shows no moving
// edge the band's contrast threshold accepts, but its outline is still the image's. Oracles:
// a render of a sunlit cylinder bus (rotationally symmetric about the line of sight) with
// one dark wing, whose roll only the wing fixes, and the true pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "homing/core/se3.hpp"
#include "homing/core/so3.hpp"
#include "homing/models/mesh_edges.hpp"
#include "homing/models/mesh_primitives.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/presets.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "homing/tracker/silhouette/silhouette_modality.hpp"
#include "satellite_world.hpp"

namespace homing::tracker::silhouette {
namespace {

using core::SE3;
using core::Vec3;

// A 12 cm white cylinder along z (the docking axis) and, on a yoke along +x, a 20 x 8 cm
// wing, both of albedo 0.05: a few grey levels above black, under the edges' contrast threshold.
std::shared_ptr<const models::TriangleMesh> BusWithDarkWing() {
  models::TriangleMesh m;
  models::AddCylinderBetween(m, Vec3(0, 0, -0.06), Vec3(0, 0, 0.06), 0.06, 48, "white", "bus");
  models::AddBox(m, SE3(core::Mat3::Identity(), Vec3(0.08, 0, 0)), Vec3(0.02, 0.004, 0.004), "cell", "yoke");
  models::AddBox(m, SE3(core::Mat3::Identity(), Vec3(0.20, 0, 0)), Vec3(0.10, 0.04, 0.002), "cell", "wing");
  m.materials[m.MaterialIndex("cell")].albedo = 0.05f;
  return std::make_shared<const models::TriangleMesh>(std::move(m));
}

struct RolledRun {
  double roll_error_deg = 0.0, position_error_mm = 0.0;
  TrackResult last;
};

// Tracks the still image for ten frames from the truth rolled 2 deg about the line of sight.
RolledRun TrackRolledStart(const std::vector<std::string>& modalities) {
  const auto mesh = BusWithDarkWing();
  auto scene = models::RayScene::Create();
  EXPECT_TRUE(scene->AddObject(mesh, SE3()));
  scene->Commit();
  const core::PinholeCamera camera = test::LabCameraWithDistortion();
  const SE3 truth = test::CameraLookingAt(Vec3(0.03, 0.02, 0.9), Vec3(0.05, 0, 0));
  const cv::Mat image = test::RenderScene(*scene, camera, truth, 3, 8.0, Vec3(0.35, 0.25, 0.9), 0.03);

  const models::DetailParams detail{.focal_px = 880, .distance_m = 0.9, .min_length_px = 4, .min_separation_px = 6};
  ModelTrackerConfig config;
  config.levels = edge::PresetC1(models::PruneForDistance(models::CreaseEdges(*mesh), detail));
  config.levels[0].params.sample_step_px = 4.0;
  config.levels[0].modalities = modalities;
  auto tracker = ModelTracker::Create(config, camera, &*scene);
  EXPECT_TRUE(tracker) << tracker.error();
  const SE3 roll(core::ExpSO3(Vec3(0, 0, 2.0 * core::kDeg)), Vec3::Zero());  // about the camera's axis
  tracker->Initialize(roll * truth, false);
  RolledRun out;
  for (int frame = 0; frame < 10; ++frame) out.last = tracker->Track(image);
  const SE3 delta = out.last.cMo * truth.Inverse();
  out.roll_error_deg = std::abs(core::LogSO3(delta.rotation()).z()) / core::kDeg;
  out.position_error_mm = 1e3 * (out.last.cMo.translation() - truth.translation()).norm();
  return out;
}

// With its outline, the wing pulls the roll back to the truth (measured: 0.02 deg, 0.4 mm);
// the edges alone see the symmetric bus and leave the roll where it started (2.3 deg).
TEST(SilhouetteModality, ADarkWingsOutlineFixesTheRollTheEdgesCannot) {
  const RolledRun edges = TrackRolledStart({"edge"});
  const RolledRun both = TrackRolledStart({"edge", "silhouette"});
  std::printf("edges: roll %.3f deg, %.3f mm; edges + silhouette: roll %.3f deg, %.3f mm\n", edges.roll_error_deg,
              edges.position_error_mm, both.roll_error_deg, both.position_error_mm);
  ASSERT_TRUE(both.last.target_found);
  const ModalityReport* outline = both.last.ReportOf("silhouette");
  ASSERT_NE(outline, nullptr);
  EXPECT_GT(outline->used, 100);
  EXPECT_GT(outline->found_fraction, 0.9);
  EXPECT_LT(both.roll_error_deg, 0.3);
  EXPECT_LT(both.position_error_mm, 1.0);
  EXPECT_GT(edges.roll_error_deg, 1.5);
}

// The modality needs the target's mesh: without a scene it is refused by name.
TEST(SilhouetteModality, WithoutAMeshItIsRefused) {
  ModelTrackerConfig config;
  config.levels = edge::PresetC1(models::CreaseEdges(*BusWithDarkWing()));
  config.levels[0].modalities = {"edge", "silhouette"};
  const auto tracker = ModelTracker::Create(config, core::Camera{test::LabCameraWithDistortion()}, nullptr);
  ASSERT_FALSE(tracker);
  EXPECT_NE(tracker.error().find("silhouette needs the target's mesh"), std::string::npos) << tracker.error();
}

}  // namespace
}  // namespace homing::tracker::silhouette
