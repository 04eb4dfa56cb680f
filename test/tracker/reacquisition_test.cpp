// Re-acquisition after a loss and the start check's silhouette half, on the rendered
// mock-up: a second of occlusion on a moving approach, and a start that explains the
// image's bright pixels only at the right pose.
#include <gtest/gtest.h>

#include <expected>
#include <string>

#include <opencv2/imgproc.hpp>

#include "homing/core/so3.hpp"
#include "homing/tracker/edge/presets.hpp"
#include "homing/tracker/edge/silhouette_check.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "satellite_world.hpp"

namespace homing::tracker {
namespace {

using core::SE3;
using core::Vec3;

// The camera at 1.2 m, 20 deg off the docking axis, approaching the target's centre at
// seed 004's 0.015 m/s and 15 Hz (1 mm a frame).
SE3 ApproachPose(int k) {
  const Vec3 dir = Vec3(std::sin(20 * core::kDeg), 0.0, std::cos(20 * core::kDeg));
  return test::CameraLookingAt((1.2 - 0.001 * k) * dir, Vec3::Zero());
}

double PositionErrorPct(const SE3& est, const SE3& truth) {
  return 100.0 * (est.translation() - truth.translation()).norm() / truth.translation().norm();
}

// The mock-up's C2 tracker, every other setting its default.
std::expected<ModelTracker, std::string> MockupTracker(const test::SatelliteWorld& w, const core::Camera& camera) {
  ModelTrackerConfig config;
  config.levels = edge::PresetC2(models::BuildSatelliteFarModel(w.params), models::BuildSatelliteNearModel(w.params));
  return ModelTracker::Create(config, camera, &w.scene);
}

// Frames 10-24 (one second) show a black disc over the whole target: the tracker goes
// LOST, then FAILED, searches from its last pose every frame meanwhile, and holds the
// target again within a few frames of it showing, to seed 004's accuracy.
TEST(Reacquisition, AnOccludedSecondIsLostThenTrackedAgain) {
  const test::SatelliteWorld w = test::MakeSatelliteWorld();
  const core::Camera camera{test::LabCameraWithDistortion()};
  auto tracker = MockupTracker(w, camera);
  ASSERT_TRUE(tracker) << tracker.error();
  tracker->Initialize(ApproachPose(0));
  int reacquired_at = -1, reacquiring_frames = 0;
  for (int k = 0; k < 45; ++k) {
    cv::Mat image = test::RenderSatellite(w, camera, ApproachPose(k), 2, 8.0);
    if (k >= 10 && k < 25) cv::circle(image, {image.cols / 2, image.rows / 2}, 400, cv::Scalar(0), cv::FILLED);
    const TrackResult r = tracker->Track(image);
    if (k < 10) {
      EXPECT_EQ(r.status.state, core::TrackerState::kNormal) << "frame " << k;
    }
    if (k >= 10 && k < 25) {
      EXPECT_FALSE(r.target_found) << "frame " << k;  // nothing to see: never a NORMAL guess
      if (k >= 13) {
        EXPECT_EQ(r.status.state, core::TrackerState::kFailed) << "frame " << k;
      }
    }
    reacquiring_frames += r.reacquiring ? 1 : 0;
    // refined_cMo is where the frame's search and update went; a tracked frame keeps it.
    if (r.target_found) {
      EXPECT_EQ((r.refined_cMo.translation() - r.cMo.translation()).norm(), 0.0) << "frame " << k;
    }
    if (r.reacquired && reacquired_at < 0) reacquired_at = k;
    if (reacquired_at >= 0) {
      EXPECT_TRUE(r.target_found) << "frame " << k;
      EXPECT_LT(PositionErrorPct(r.cMo, ApproachPose(k)), 0.5) << "frame " << k;
    }
  }
  EXPECT_GE(reacquired_at, 25);
  EXPECT_LE(reacquired_at, 28);                       // within three frames of the target showing again
  EXPECT_EQ(reacquiring_frames, reacquired_at - 12);  // from the frame after FAILED to the one that found it
}

// The silhouette: every bright pixel lies on the mock-up at the true pose; shifted 5 % across
// the line of sight, a large part of them lies off it. A grey scene (no dark background)
// says nothing.
TEST(Reacquisition, TheSilhouetteExplainsTheImageOnlyAtTheRightPose) {
  const test::SatelliteWorld w = test::MakeSatelliteWorld();
  const core::Camera camera{test::LabCameraWithDistortion()};
  const SE3 truth = ApproachPose(0);
  cv::Mat image;
  test::RenderSatellite(w, camera, truth, 2, 8.0).convertTo(image, CV_32F);
  const models::TriangleMesh& mesh = w.scene.mesh(0);
  const auto right = edge::FitSilhouette(image, camera, mesh, truth, 16.0);
  ASSERT_TRUE(right);
  EXPECT_GT(right->bright_pixels, 1000);
  EXPECT_GT(right->explained, 0.99);
  const SE3 shifted(truth.rotation(), truth.translation() + Vec3(0.05 * 1.2, 0.0, 0.0));
  const auto wrong = edge::FitSilhouette(image, camera, mesh, shifted, 16.0);
  ASSERT_TRUE(wrong);
  EXPECT_LT(wrong->explained, 0.8);
  EXPECT_FALSE(edge::FitSilhouette(cv::Mat(image.size(), CV_32F, cv::Scalar(128)), camera, mesh, truth, 16.0));
}

// The periodic check while tracking: from frame 10 a bright square that is not the target
// (40 px, where the target is not) shows beside it. The edges still track, but the image's
// bright pixels are no longer explained: every frame is UNCERTAIN for the silhouette, the
// 15th in a row FAILED, and the search from the last pose that passed goes on failing the
// start check until the square is gone (frame 40); then tracked again within 0.5 %.
TEST(Reacquisition, AnUnexplainedBrightObjectIsUncertainThenFailed) {
  const test::SatelliteWorld w = test::MakeSatelliteWorld();
  const core::Camera camera{test::LabCameraWithDistortion()};
  auto tracker = MockupTracker(w, camera);
  ASSERT_TRUE(tracker) << tracker.error();
  ASSERT_EQ(tracker->config().health.verify_every_frames, 1);
  ASSERT_EQ(tracker->config().health.verify_failures_to_reacquire, 15);
  tracker->Initialize(ApproachPose(0));
  int reacquired_at = -1;
  for (int k = 0; k < 50; ++k) {
    cv::Mat image = test::RenderSatellite(w, camera, ApproachPose(k), 2, 8.0);
    if (k >= 10 && k < 40) cv::rectangle(image, cv::Rect(20, 20, 40, 40), cv::Scalar(200), cv::FILLED);
    const TrackResult r = tracker->Track(image);
    if (k < 10) {
      EXPECT_EQ(r.status.state, core::TrackerState::kNormal) << "frame " << k;
      EXPECT_GT(r.start_explained, 0.98) << "frame " << k;
    } else if (k < 24) {
      EXPECT_TRUE(r.target_found) << "frame " << k;
      EXPECT_TRUE(r.uncertain) << "frame " << k;
      EXPECT_EQ(r.reason, FrameReason::kCheckSilhouette) << "frame " << k;
      EXPECT_LT(r.start_explained, 0.98) << "frame " << k;
    } else if (k < 40) {
      EXPECT_FALSE(r.target_found) << "frame " << k;
      EXPECT_EQ(r.status.state, core::TrackerState::kFailed) << "frame " << k;
    }
    if (r.reacquired && reacquired_at < 0) reacquired_at = k;
    if (reacquired_at >= 0) {
      EXPECT_TRUE(r.target_found) << "frame " << k;
      EXPECT_LT(PositionErrorPct(r.cMo, ApproachPose(k)), 0.5) << "frame " << k;
    }
  }
  EXPECT_GE(reacquired_at, 40);
  EXPECT_LE(reacquired_at, 43);
}

// The check's edge map is cached per image: a second frame in the same buffer is scored on
// its own edges, even where a sample of its pixels (black space) matches the first's. At the
// true pose the first frame passes; the second, rendered 5 % across the line of sight into
// the same buffer, fails at that pose.
TEST(Reacquisition, ANewFrameInTheSameBufferIsCheckedOnItsOwnEdges) {
  const test::SatelliteWorld w = test::MakeSatelliteWorld();
  const core::Camera camera{test::LabCameraWithDistortion()};
  auto tracker = MockupTracker(w, camera);
  ASSERT_TRUE(tracker) << tracker.error();
  const SE3 truth = ApproachPose(0);
  const SE3 shifted(truth.rotation(), truth.translation() + Vec3(0.05 * 1.2, 0.0, 0.0));
  const auto* check = dynamic_cast<const StartCheck*>(tracker->modalities(tracker->level()).front().get());
  ASSERT_NE(check, nullptr);
  // Black at a scatter of pixels in both frames, as space is where a target is small.
  auto blacken = [](cv::Mat& g) {
    for (int i = 0; i < 64; ++i) g.at<float>((i * 7919) % g.rows, (i * 104729) % g.cols) = 0.0f;
  };
  cv::Mat gray;
  test::RenderSatellite(w, camera, truth, 2, 8.0).convertTo(gray, CV_32F);
  blacken(gray);
  const uchar* buffer = gray.data;
  const StartVerdict first = check->CheckStart(gray, truth);
  EXPECT_TRUE(first.passes);
  test::RenderSatellite(w, camera, shifted, 2, 8.0).convertTo(gray, CV_32F);
  blacken(gray);
  ASSERT_EQ(gray.data, buffer);  // the same buffer, as a frame loop reuses it
  const StartVerdict second = check->CheckStart(gray, truth);
  EXPECT_FALSE(second.passes);
  // The edges' own half fails too (on the first frame's edge map it would pass).
  EXPECT_GT(second.score, 2.5) << "first " << first.score;
}

}  // namespace
}  // namespace homing::tracker
