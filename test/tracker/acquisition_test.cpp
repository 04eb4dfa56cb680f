// The oriented chamfer score, acquisition from a coarse prior and the start check,
// on synthetic images and the rendered mock-up.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "homing/core/pose_perturbation.hpp"
#include "homing/core/so3.hpp"
#include "homing/tracker/edge/acquisition.hpp"
#include "homing/tracker/edge/edge_pyramid_modality.hpp"
#include "homing/tracker/edge/oriented_chamfer.hpp"
#include "homing/tracker/edge/presets.hpp"
#include "satellite_world.hpp"
#include "track_report.hpp"

namespace homing::tracker::edge {
namespace {

using test_report::FoundFractionOf;
using test_report::FoundOf;
using test_report::SitesOf;

using core::SE3;
using core::Vec2;
using core::Vec3;

// Sites every 2 px along the four sides of the rectangle [x0, x1] x [y0, y1].
std::vector<EdgeSite> RectangleSites(double x0, double y0, double x1, double y1) {
  std::vector<EdgeSite> sites;
  auto side = [&](Vec2 a, Vec2 b, Vec2 n) {
    for (double s = 0.0; s <= 1.0; s += 2.0 / (b - a).norm()) {
      EdgeSite e;
      e.pixel = a + s * (b - a);
      e.normal = n;
      sites.push_back(e);
    }
  };
  side({x0, y0}, {x1, y0}, {0, 1});
  side({x1, y0}, {x1, y1}, {1, 0});
  side({x1, y1}, {x0, y1}, {0, 1});
  side({x0, y1}, {x0, y0}, {1, 0});
  return sites;
}

TEST(OrientedChamfer, ScoresTheDistanceToEdgesOfTheSiteOrientation) {
  cv::Mat image(240, 320, CV_8U, cv::Scalar(5));
  cv::rectangle(image, cv::Point(100, 80), cv::Point(220, 160), cv::Scalar(180), cv::FILLED);
  const OrientedChamfer chamfer(image);
  const auto sites = RectangleSites(100, 80, 220, 160);
  EXPECT_LT(chamfer.Score(sites), 0.8);
  EXPECT_GT(chamfer.Coverage(sites, 2.0), 0.95);
  // Shifted along x by 4 px: the vertical sides 4 px off, the horizontal ones still on.
  const auto prepared = OrientedChamfer::Prepare(sites);
  const double shifted = chamfer.Score(prepared, Vec2(4, 0));
  EXPECT_GT(shifted, 1.0);
  EXPECT_LT(shifted, 3.0);
  // The same places with their normals turned 90 deg match no edge of that orientation nearby.
  auto turned = sites;
  for (auto& s : turned) s.normal = Vec2(-s.normal.y(), s.normal.x());
  EXPECT_GT(chamfer.Score(turned), 5.0);
  // The reverse score sees what a model leaves unexplained: half the rectangle's sides.
  const std::vector<EdgeSite> half(sites.begin(), sites.begin() + sites.size() / 2);
  EXPECT_LT(chamfer.ReverseScore(prepared), 1.0);
  EXPECT_GT(chamfer.ReverseScore(OrientedChamfer::Prepare(half)), 3.0);
}

// A far, dim target on black covers less than 0.5 % of the frame: its inner edges must
// survive the stretch (a stretch by the frame's brightest 0.5 % saturates the target whole:
// there the inner square scores the truncation).
TEST(OrientedChamfer, KeepsTheInnerEdgesOfASmallDimTarget) {
  cv::Mat image(480, 640, CV_32F, cv::Scalar(1.0));
  cv::rectangle(image, cv::Point(300, 220), cv::Point(335, 255), cv::Scalar(55.0), cv::FILLED);  // 1296 px
  cv::rectangle(image, cv::Point(310, 230), cv::Point(325, 245), cv::Scalar(30.0), cv::FILLED);
  const OrientedChamfer chamfer(image);
  // Within a pixel on average (the edge pixels lie either side of the filled squares' borders).
  EXPECT_LT(chamfer.Score(RectangleSites(300, 220, 335, 255)), 1.0);
  EXPECT_LT(chamfer.Score(RectangleSites(310, 230, 325, 245)), 1.0);
  EXPECT_GT(chamfer.Coverage(RectangleSites(310, 230, 325, 245), 1.5), 0.95);
  // A frame darker than the stretch's floor is not stretched to noise: no edge at all.
  const OrientedChamfer dark(cv::Mat(480, 640, CV_32F, cv::Scalar(3.0)));
  EXPECT_DOUBLE_EQ(dark.Score(RectangleSites(300, 220, 335, 255)), dark.truncation_px());
}

// A dark panel (21 grey levels over black; Observable asks 16) beside a saturated glint,
// through a defocused lens (sigma 0.9 px): the glint holds the stretch at full scale, and
// the panel's outline must still be an edge of the map (the thresholds before missed it).
TEST(OrientedChamfer, ShowsABlurredDarkPanelBesideAGlint) {
  cv::Mat image(480, 640, CV_32F, cv::Scalar(1.0));
  cv::rectangle(image, cv::Point(200, 150), cv::Point(300, 330), cv::Scalar(22.0), cv::FILLED);
  cv::rectangle(image, cv::Point(340, 200), cv::Point(380, 260), cv::Scalar(255.0), cv::FILLED);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 0.9);
  const OrientedChamfer chamfer(image);
  EXPECT_GT(chamfer.Coverage(RectangleSites(200, 150, 300, 330), 1.5), 0.95);
  EXPECT_LT(chamfer.Score(RectangleSites(200, 150, 300, 330)), 1.0);
}

struct Rendered {
  test::SatelliteWorld world = test::MakeSatelliteWorld();
  core::Camera camera{test::LabCameraWithDistortion()};
  SE3 truth = test::CameraLookingAt(Vec3(0.89, 0.0, 1.28), Vec3::Zero());  // 1.56 m, 35 deg off the axis
  cv::Mat image = test::RenderSatellite(world, camera, truth, 2);
};

ModelTracker MakeTracker(const Rendered& r, double verify_px = 2.5) {
  ModelTrackerConfig config;
  config.levels =
      PresetC2(models::BuildSatelliteFarModel(r.world.params), models::BuildSatelliteNearModel(r.world.params));
  config.modality_options["edge"]["verify_start_max_chamfer_px"] = verify_px;
  if (verify_px == 0.0) config.modality_options["edge"]["verify_start_min_explained"] = 0.0;  // no check at all
  return std::move(*ModelTracker::Create(config, r.camera, &r.world.scene));
}

bool WithinNominal(const SE3& est, const SE3& truth) {
  const Vec3 dt_pct = 100.0 * (est.translation() - truth.translation()) / truth.translation().norm();
  const double rot_deg = core::LogSO3(est.rotation() * truth.rotation().transpose()).norm() / core::kDeg;
  return std::abs(dt_pct.x()) < 0.04 && std::abs(dt_pct.y()) < 0.04 && std::abs(dt_pct.z()) < 0.25 && rot_deg < 1.0;
}

// From coarse priors (range 20 %, attitude 30 deg, bearing anywhere in the image), the
// tracker acquires to the nominal accuracy and says so.
TEST(Acquisition, CoarsePriorsAcquireToTheNominalAccuracy) {
  const Rendered r;
  const core::CoarsePrior prior{.range_pct = 20, .attitude_deg = 30, .anywhere_in_image = true, .seed = 5};
  for (std::uint64_t draw = 0; draw < 4; ++draw) {
    ModelTracker tracker = MakeTracker(r);
    const SE3 start = core::DrawCoarsePrior(r.truth, r.camera, prior, draw);
    const AcquisitionResult a = Acquire(tracker, r.image, start);
    EXPECT_TRUE(a.acquired) << "draw " << draw << " fit " << a.score_px;
    EXPECT_TRUE(WithinNominal(a.cMo, r.truth)) << "draw " << draw;
    EXPECT_LT(a.score_px, 1.5) << "draw " << draw;
    EXPECT_EQ(tracker.Track(r.image).status.state, core::TrackerState::kNormal);
  }
}

// A start far off (12 % and 12 deg) locks onto a wrong pose; without the start check the
// health says NORMAL while wrong, with it the tracker goes LOST and then FAILED.
TEST(Acquisition, StartCheckTurnsAWrongLockIntoLostNotNormal) {
  const Rendered r;
  const core::InitialPoseError error{.translation_pct = 12.0, .rotation_deg = 12.0, .seed = 3};
  int wrong_and_normal_without = 0;
  for (std::uint64_t draw = 0; draw < 6; ++draw) {
    for (const double verify : {2.5, 0.0}) {
      ModelTracker tracker = MakeTracker(r, verify);
      tracker.Initialize(core::PerturbPose(r.truth, error, draw));
      for (int k = 0; k < 4; ++k) {
        const TrackResult t = tracker.Track(r.image);
        const bool wrong = !WithinNominal(t.cMo, r.truth);
        const bool normal = t.status.state == core::TrackerState::kNormal;
        if (verify > 0) {
          EXPECT_FALSE(wrong && normal) << "draw " << draw << " frame " << k;
        }
        if (verify == 0 && k == 3) wrong_and_normal_without += wrong && normal ? 1 : 0;
      }
    }
  }
  EXPECT_GE(wrong_and_normal_without, 1);  // the check is what makes the difference
}

}  // namespace
}  // namespace homing::tracker::edge
