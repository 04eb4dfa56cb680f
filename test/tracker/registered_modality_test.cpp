// A modality from outside tracker/ (test/modalities/fiducials), built by name through the
// registry: the model tracker runs its lifecycle, the one optimizer uses its residuals,
// its report reaches the result and the health policy, and its fields are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "fiducial_modality.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/models/satellite.hpp"
#include "homing/tracker/edge/presets.hpp"
#include "homing/tracker/modality_registry.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "satellite_world.hpp"

namespace homing::tracker {
namespace {

using core::SE3;
using core::Vec3;
using test_modalities::Fiducial;

const core::PinholeCamera kCamera = test::LabCameraWithDistortion();

// Eight fiducials on the mock-up's bus corners, measured at the true pose.
std::vector<Fiducial> FiducialsAt(const SE3& cMo) {
  std::vector<Fiducial> out;
  for (int i = 0; i < 8; ++i) {
    const Vec3 p_o(i & 1 ? 0.06 : -0.06, i & 2 ? 0.05 : -0.05, i & 4 ? 0.07 : -0.07);
    out.push_back({p_o, *kCamera.ProjectPoint(cMo * p_o)});
  }
  return out;
}

ModelTrackerConfig Config(std::vector<std::string> modalities) {
  ModelTrackerConfig config;
  config.levels = edge::PresetC1(models::BuildSatelliteDetailedModel(models::SatelliteParams{}));
  config.levels[0].modalities = std::move(modalities);
  return config;
}

const SE3 kTruth = test::CameraLookingAt(Vec3(0.15, -0.1, 0.9), Vec3::Zero());
const SE3 kStart = SE3::Exp((core::Twist() << 0.01, -0.008, 0.02, 0.02, -0.015, 0.01).finished()) * kTruth;

TEST(ModalityRegistry, ListsTheBuiltInsAndTheTestTreesModality) {
  const std::vector<std::string> names = ModalityRegistry::Global().Names();
  for (const char* name : {"edge", "klt", "fiducials"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  const ModalityEntry* e = ModalityRegistry::Global().Find("fiducials");
  ASSERT_NE(e, nullptr);
  ASSERT_EQ(e->fields.size(), 2u);
  EXPECT_EQ(e->fields[0].name, "sigma_px");
  EXPECT_DOUBLE_EQ(e->fields[0].default_value, 0.5);
  EXPECT_FALSE(ModalityRegistry::Global().Add(*e));  // a name is registered once
}

TEST(ModalityRegistry, TheTrackerRecoversThePoseFromARegisteredModalityAlone) {
  test_modalities::SetFiducials(FiducialsAt(kTruth));
  auto tracker = ModelTracker::Create(Config({"fiducials"}), kCamera);
  ASSERT_TRUE(tracker) << tracker.error();
  tracker->Initialize(kStart);
  const int searches = test_modalities::FiducialSearches();
  const cv::Mat blank(480, 640, CV_32F, cv::Scalar(0));  // nothing but the fiducials to go on
  const TrackResult r = tracker->Track(blank);
  EXPECT_EQ(test_modalities::FiducialSearches() - searches, tracker->config().correspondence_iterations);
  ASSERT_TRUE(r.target_found);
  ASSERT_EQ(r.modalities.size(), 1u);
  EXPECT_EQ(r.modalities[0].name, "fiducials");
  EXPECT_EQ(r.modalities[0].used, 8);
  const core::PoseError e = core::PoseDifference(r.cMo, kTruth);
  EXPECT_LT(e.translation_m, 1e-9);
  EXPECT_LT(e.rotation_rad, 1e-9);
  EXPECT_LT(r.start_fit_px, 0.0);  // no modality of the band checks a start
}

TEST(ModalityRegistry, TheHealthPolicyReadsTheRegisteredModalitysReport) {
  std::vector<Fiducial> three = FiducialsAt(kTruth);
  three.resize(3);  // below min_fiducials = 4: its own minimum is not met
  test_modalities::SetFiducials(three);
  auto tracker = ModelTracker::Create(Config({"fiducials"}), kCamera);
  ASSERT_TRUE(tracker);
  tracker->Initialize(kTruth);
  const TrackResult r = tracker->Track(cv::Mat(480, 640, CV_32F, cv::Scalar(0)));
  EXPECT_FALSE(r.target_found);
  ASSERT_EQ(r.modalities.size(), 1u);
  EXPECT_FALSE(r.modalities[0].enough);
}

TEST(ModalityRegistry, ARegisteredModalityJoinsTheEdgesOnARenderedFrame) {
  const test::SatelliteWorld world = test::MakeSatelliteWorld();
  const cv::Mat image = test::RenderSatellite(world, kCamera, kTruth, 3, 0.0);
  test_modalities::SetFiducials(FiducialsAt(kTruth));
  auto tracker = ModelTracker::Create(Config({"edge", "fiducials"}), kCamera, &world.scene);
  ASSERT_TRUE(tracker) << tracker.error();
  tracker->Initialize(kStart, false);
  TrackResult r;
  for (int frame = 0; frame < 3; ++frame) r = tracker->Track(image);
  for (const auto& m : r.modalities)
    std::printf("%s: %d of %d, enough %d\n", m.name.c_str(), m.used, m.candidates, int(m.enough));
  ASSERT_TRUE(r.target_found);
  ASSERT_NE(r.ReportOf("edge"), nullptr);
  ASSERT_NE(r.ReportOf("fiducials"), nullptr);
  EXPECT_GT(r.ReportOf("edge")->used, 100);
  const core::PoseError e = core::PoseDifference(r.cMo, kTruth);
  std::printf("edges + fiducials: %.4f mm, %.4f deg\n", e.translation_m * 1e3, e.rotation_rad / core::kDeg);
  EXPECT_LT(e.translation_m, 2e-4);
  EXPECT_LT(e.rotation_rad, 0.05 * core::kDeg);
}

TEST(ModalityRegistry, ARegisteredModalitysFieldsAreCheckedByName) {
  ModelTrackerConfig config = Config({"fiducials"});
  config.modality_options["fiducials"]["sigma_px"] = 50.0;
  auto bad = ModelTracker::Create(config, kCamera);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("fiducials.sigma_px"), std::string::npos) << bad.error();
  EXPECT_NE(bad.error().find("[0.01, 10] px"), std::string::npos) << bad.error();
  config.modality_options["fiducials"] = {{"sigma", 1.0}};
  bad = ModelTracker::Create(config, kCamera);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("not a field of (sigma_px, min_fiducials)"), std::string::npos) << bad.error();
  config = Config({"fiducials", "radar"});
  bad = ModelTracker::Create(config, kCamera);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("unknown modality 'radar'"), std::string::npos) << bad.error();
}

}  // namespace
}  // namespace homing::tracker
