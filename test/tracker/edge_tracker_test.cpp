// The moving-edge tracker by stage, against ground truth: the moving-edge search on
// synthetic edges with a known subpixel position, pose recovery from a perturbed pose on
// noise-free renders, distance-based model switching with hysteresis, and failure paths
// that end in LOST/FAILED instead of a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>

#include "homing/core/look_at.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/core/so3.hpp"
#include "homing/models/satellite.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/edge_pyramid_modality.hpp"
#include "homing/tracker/edge/moving_edge.hpp"
#include "homing/tracker/edge/presets.hpp"
#include "homing/tracker/model_tracker.hpp"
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

// A vertical step edge at x = edge_x (exact area coverage per pixel), dark left.
cv::Mat StepEdge(double edge_x, float dark, float bright) {
  cv::Mat img(64, 100, CV_32F);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const double cover = std::clamp(x + 0.5 - edge_x, 0.0, 1.0);  // fraction of the pixel right of the edge
      img.at<float>(y, x) = float(dark + (bright - dark) * cover);
    }
  }
  return img;
}

TEST(MovingEdge, FindsAStepEdgeToSubpixelAccuracy) {
  EdgeTrackerParams p;
  for (double edge : {50.0, 50.25, 50.5, 50.8}) {
    const cv::Mat img = StepEdge(edge, 20.0f, 200.0f);
    const auto m = SearchMovingEdge(img, Vec2(47.0, 30.0), Vec2(1, 0), 6, 0.0, p);
    ASSERT_TRUE(m);
    // The edge lies between the pixel centres at x = edge - 0.5 and edge + 0.5.
    EXPECT_NEAR(47.0 + m->offset_px, edge - 0.5 + 0.5, 0.01) << edge;
    EXPECT_GT(m->contrast, 0.0);
  }
}

// A dim step (contrast 20 grey levels, as a dark panel's against space) through a defocused
// lens (Gaussian, sigma 0.9 px): its central difference peaks at 7.3, below the 8 of the
// threshold, while its profile spans the 16 that Observable asks. It is found, in place;
// a ramp of the same change beside a sharp edge is not preferred to the sharp edge.
TEST(MovingEdge, FindsABlurredDimStepThatObservablePromises) {
  EdgeTrackerParams p;
  for (double edge : {50.0, 50.3, 50.6}) {
    cv::Mat img = StepEdge(edge, 4.0f, 24.0f), blurred;
    cv::GaussianBlur(img, blurred, cv::Size(0, 0), 0.9);
    const EdgeProfileSearch s = SearchEdgeProfile(blurred, Vec2(47.0, 30.0), Vec2(1, 0), 6, 0.0, p, 3);
    EXPECT_TRUE(Observable(s, p));
    ASSERT_EQ(s.matches.size(), 1u) << edge;
    EXPECT_LT(std::abs(s.matches[0].contrast), p.min_contrast);  // the peak alone would not pass
    // To a tenth of a pixel: the area rule's +-2 px window holds 2.2 sigma of this blur.
    EXPECT_NEAR(47.0 + s.matches[0].offset_px, edge, 0.1) << edge;
  }
  // Far from any edge the same dim image shows none.
  cv::Mat flat = StepEdge(50.0, 4.0f, 24.0f), blurred;
  cv::GaussianBlur(flat, blurred, cv::Size(0, 0), 0.9);
  EXPECT_FALSE(SearchMovingEdge(blurred, Vec2(30.0, 30.0), Vec2(1, 0), 6, 0.0, p));
  // A sharp edge in range is taken alone: the step test is the fallback.
  const cv::Mat both = blurred + StepEdge(54.5, 0.0f, 100.0f);
  const auto all = SearchMovingEdges(both, Vec2(49.0, 30.0), Vec2(1, 0), 8, 0.0, p, 3);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NEAR(49.0 + all[0].offset_px, 54.5, 0.05);
}

TEST(MovingEdge, KeepsTheExpectedPolarityAndRange) {
  EdgeTrackerParams p;
  const cv::Mat img = StepEdge(50.0, 200.0f, 20.0f);                               // bright to dark: negative contrast
  EXPECT_FALSE(SearchMovingEdge(img, Vec2(47.0, 30.0), Vec2(1, 0), 6, +90.0, p));  // wrong sign
  const auto m = SearchMovingEdge(img, Vec2(47.0, 30.0), Vec2(1, 0), 6, -90.0, p);
  ASSERT_TRUE(m);
  EXPECT_LT(m->contrast, 0.0);
  EXPECT_FALSE(SearchMovingEdge(img, Vec2(40.0, 30.0), Vec2(1, 0), 6, 0.0, p));  // 10 px away: out of range
  EXPECT_FALSE(SearchMovingEdge(cv::Mat(64, 100, CV_32F, cv::Scalar(7)), Vec2(47, 30), Vec2(1, 0), 6, 0.0, p));
}

TEST(MovingEdge, KeepsWeakerEdgesAsHypothesesStrongestFirst) {
  EdgeTrackerParams p;
  // A weak step at x = 50 (20 -> 60) and a strong one of the same sign at x = 54.5 (60 -> 220).
  cv::Mat img = StepEdge(50.0, 20.0f, 60.0f);
  const cv::Mat strong = StepEdge(54.5, 0.0f, 160.0f);
  img += strong;
  const auto all = SearchMovingEdges(img, Vec2(49.0, 30.0), Vec2(1, 0), 8, 0.0, p, 3);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_NEAR(49.0 + all[0].offset_px, 54.5, 0.02);  // the strongest first: the seed's maximum-likelihood edge
  EXPECT_NEAR(49.0 + all[1].offset_px, 50.0, 0.02);
  EXPECT_GT(std::abs(all[0].contrast), 3.0 * std::abs(all[1].contrast));
  // One hypothesis: the strongest edge alone, at its true position (not the weak one nearer the site).
  const auto one = SearchMovingEdges(img, Vec2(49.0, 30.0), Vec2(1, 0), 8, 0.0, p, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(49.0 + one[0].offset_px, 54.5, 0.02);
}

core::PinholeCamera Camera() { return test::LabCameraWithDistortion(); }
using test::CameraLookingAt;
using World = test::SatelliteWorld;
World MakeWorld() { return test::MakeSatelliteWorld(); }
cv::Mat Render(const World& w, const SE3& cMo, int supersampling = 3, double noise_e = 0.0) {
  return test::RenderSatellite(w, Camera(), cMo, supersampling, noise_e);
}

models::LineModel CubeModel(double side) {  // like ViSP's mbt/cube.cao
  models::LineModel m;
  for (int i = 0; i < 8; ++i) m.points.emplace_back(i & 1 ? side : 0, i & 2 ? side : 0, i & 4 ? side : 0);
  const int faces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  for (const auto& f : faces) m.faces.push_back({{f[0], f[1], f[2], f[3]}, "", {}});
  return m;
}

struct PoseRecovery {
  core::PoseError error;
  TrackResult result;
};

PoseRecovery Recover(const models::RayScene& scene, const models::LineModel& model, const SE3& truth,
                     const cv::Mat& image, double sample_step_px = 5.0) {
  ModelTrackerConfig config;
  config.levels = PresetC1(model);
  config.levels[0].params.sample_step_px = sample_step_px;
  auto tracker = ModelTracker::Create(config, Camera(), &scene);
  EXPECT_TRUE(tracker) << tracker.error();
  const SE3 start = SE3::Exp((core::Twist() << 0.002, -0.0015, 0.004, 0.004, -0.003, 0.005).finished()) * truth;
  tracker->Initialize(start);
  TrackResult r;
  for (int frame = 0; frame < 3; ++frame) r = tracker->Track(image);
  return {core::PoseDifference(r.cMo, truth), r};
}

// Exact visibility against the renderer's range image: sites the occlusion rays keep lie
// on the visible surface (the rendered range at their pixel is theirs), and the front-
// facing sites they drop lie behind something nearer.
// a .cao circle of radius 10 km (one of the bad inputs tried) was stepped
// site by site along its whole projection, over a minute per frame; its sites now thin
// out beyond a few image perimeters, and a model that fits the image is sampled as before.
TEST(EdgeModality, AHugeCircleIsSampledInBoundedTime) {
  models::LineModel model;
  model.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  model.circles.push_back({0, 1, 2, 10000.0, "", {}});
  const EdgeModality huge(model, EdgeTrackerParams{}, Camera(), nullptr);
  const SE3 cMo = CameraLookingAt(Vec3(0.3, -0.2, 50.0), Vec3(0, 0, 0));
  const auto t0 = std::chrono::steady_clock::now();
  const auto sites = huge.SampleVisibleEdges(cMo, 3.0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  const double perimeter_px = 2.0 * (Camera().width_px + Camera().height_px);
  EXPECT_LT(static_cast<double>(sites.size()), 72 * 4 * perimeter_px / 3.0);  // 72 chords, each capped
  // The mock-up's far model at 1 m: sampled as ever (the tracking tests keep their numbers).
  const World w = MakeWorld();
  const models::LineModel far = models::BuildSatelliteFarModel(w.params);
  const EdgeModality normal(far, EdgeTrackerParams{}, Camera(), nullptr);
  const auto a = normal.SampleVisibleEdges(CameraLookingAt(Vec3(0.2, -0.1, 1.0), Vec3(0, 0, 0)), 3.0);
  EXPECT_GT(a.size(), 100u);
}

TEST(EdgeModality, VisibilityAgreesWithTheRenderedRangeImage) {
  const World w = MakeWorld();
  const SE3 truth = CameraLookingAt(Vec3(0.22, -0.1, 0.45), Vec3(0, 0, 0));  // antennas hide parts of the bus
  sim::RenderOptions opt;
  opt.supersampling = 1;
  sim::Lighting light;
  light.suns.push_back({Vec3(0.35, 0.25, 0.9).normalized(), 1.0, true});
  const auto render = sim::Renderer(Camera(), opt).Render(w.scene, truth.Inverse(), light, {});
  const models::LineModel model = models::BuildSatelliteDetailedModel(w.params);
  EdgeTrackerParams params;
  const EdgeModality with_rays(model, params, Camera(), &w.scene), faces_only(model, params, Camera(), nullptr);
  const auto visible = with_rays.SampleVisibleEdges(truth, 3.0);
  const auto candidates = faces_only.SampleVisibleEdges(truth, 3.0);
  ASSERT_GT(candidates.size(), visible.size() + 20) << "the view must have occluded edges";
  // Nearest rendered range in the 3x3 neighbourhood (an edge pixel may show either side).
  auto nearest_range = [&](const Vec2& px) {
    float best = std::numeric_limits<float>::infinity();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = static_cast<int>(std::lround(px.x())) + dx, y = static_cast<int>(std::lround(px.y())) + dy;
        if (x >= 0 && y >= 0 && x < 640 && y < 480) best = std::min(best, render.range.at<float>(y, x));
      }
    return best;
  };
  auto is_visible_site = [](const std::vector<EdgeSite>& set, const EdgeSite& s) {
    return std::any_of(set.begin(), set.end(),
                       [&](const EdgeSite& v) { return (v.point_o - s.point_o).norm() < 1e-9; });
  };
  int agree_visible = 0, agree_hidden = 0, hidden = 0;
  for (const EdgeSite& s : candidates) {
    const double r = (truth * s.point_o).norm();
    const double rendered = nearest_range(s.pixel);
    if (is_visible_site(visible, s)) {
      agree_visible += std::abs(rendered - r) < 0.004;  // on the visible surface (4 mm: panel thickness, pixel size)
    } else {
      ++hidden;
      agree_hidden += rendered < r - 0.0005;  // something nearer covers it (yokes and rings: 1-4 mm nearer)
    }
  }
  std::printf("visible sites %zu (%d on the rendered surface), hidden %d (%d behind nearer surface)\n", visible.size(),
              agree_visible, hidden, agree_hidden);
  EXPECT_GE(agree_visible, 0.97 * visible.size());
  EXPECT_GE(agree_hidden, 0.97 * hidden);
}

TEST(ModelTracker, RecoversAPerturbedPoseOnANoiseFreeRenderOfAnExactModel) {
  auto scene = models::RayScene::Create();
  ASSERT_TRUE(scene->AddObject(std::make_shared<const models::TriangleMesh>(models::BuildCubeMesh(0.084)), SE3()));
  scene->Commit();
  const SE3 truth = CameraLookingAt(Vec3(0.16, -0.12, 0.3), Vec3(0.042, 0.042, 0.042));
  sim::RenderOptions opt;
  opt.supersampling = 4;
  sim::Lighting light;
  light.ambient = 0.1;
  light.suns.push_back({Vec3(0.5, -0.3, 0.8).normalized(), 1.0, true});
  sim::SensorModel sensor;
  sensor.shot_noise = false;
  sensor.read_noise_electrons = 0.0;
  const cv::Mat image = sim::Renderer(Camera(), opt).Render(*scene, truth.Inverse(), light, sensor).image;
  // Sites every 2 px: this checks the update itself, not C1's sampling density.
  const PoseRecovery p = Recover(*scene, CubeModel(0.084), truth, image, 2.0);
  std::printf("cube pose recovery: %.4f mm, %.4f deg, %d/%d sites, residual %.3f px\n", p.error.translation_m * 1e3,
              p.error.rotation_rad * 180 / M_PI, FoundOf(p.result), SitesOf(p.result), p.result.residual_rms_px);
  ASSERT_TRUE(p.result.target_found);
  EXPECT_LT(p.error.translation_m, 1e-4);
  EXPECT_LT(p.error.rotation_rad * 180 / M_PI, 0.01);
  // The reported covariance is consistent with the error (within 5 sigma).
  const double sigma_t = std::sqrt(p.result.covariance.topLeftCorner<3, 3>().trace());
  EXPECT_GT(sigma_t, 0.0);
  EXPECT_LT(p.error.translation_m, 5.0 * sigma_t);
}

TEST(ModelTracker, RecoversAPerturbedPoseOnTheMockup) {
  // The detailed line model ignores the panels' 1.2 mm thickness and the MLI's glints:
  // the error is that of a real simplified model, reported here.
  const World w = MakeWorld();
  const SE3 truth = CameraLookingAt(Vec3(0.05, -0.08, 0.5), Vec3(0, 0, 0.02));
  const PoseRecovery p = Recover(w.scene, models::BuildSatelliteDetailedModel(w.params), truth, Render(w, truth));
  std::printf("mock-up pose recovery: %.4f mm, %.4f deg, %d/%d sites, residual %.3f px\n", p.error.translation_m * 1e3,
              p.error.rotation_rad * 180 / M_PI, FoundOf(p.result), SitesOf(p.result), p.result.residual_rms_px);
  ASSERT_TRUE(p.result.target_found);
  EXPECT_LT(p.error.translation_m / truth.translation().norm(), 0.0004);  // 0.04 % of the distance
  EXPECT_LT(p.error.rotation_rad * 180 / M_PI, 0.1);
}

TEST(ModelTracker, SwitchesModelsByDistanceWithHysteresis) {
  const World w = MakeWorld();
  ModelTrackerConfig config;
  config.levels = PresetC2(models::BuildSatelliteFarModel(w.params), models::BuildSatelliteNearModel(w.params));
  auto tracker = ModelTracker::Create(config, Camera(), &w.scene);
  ASSERT_TRUE(tracker);
  // Bands: far [0.43, inf), near [0, 0.43); hysteresis 0.02 m: far is left below 0.41 m and
  // near at 0.45 m and above.
  const double distances[] = {0.47, 0.45, 0.43, 0.42, 0.405, 0.40, 0.42, 0.44, 0.448, 0.455, 0.47};
  const char* expected[] = {"far", "far", "far", "far", "far", "near", "near", "near", "near", "near", "far"};
  auto pose_at = [&](double d) { return CameraLookingAt(Vec3(0.02, -0.03, 0.0) + Vec3(0, 0, d), Vec3(0, 0, 0)); };
  tracker->Initialize(pose_at(0.48));
  for (int i = 0; i < 11; ++i) {
    const TrackResult r = tracker->Track(Render(w, pose_at(distances[i]), 2));
    std::printf("frame %d d=%.3f model=%s found=%d/%d frac=%.2f res=%.3f err=%.3f mm\n", i, distances[i],
                r.model.c_str(), FoundOf(r), SitesOf(r), FoundFractionOf(r), r.residual_rms_px,
                1e3 * core::PoseDifference(r.cMo, pose_at(distances[i])).translation_m);
    EXPECT_TRUE(r.target_found) << "frame " << i;
    // The level is chosen from the pose at the start of the frame (the previous estimate).
    EXPECT_EQ(r.model, expected[i]) << "frame " << i << " at " << distances[i] << " m";
    // 1 to 2 cm per frame is 20x the seed's nominal speed; the switch must not lose the target.
    EXPECT_LT(core::PoseDifference(r.cMo, pose_at(distances[i])).translation_m, 0.003 * distances[i]) << "frame " << i;
  }
}

// Seed 004 Table II's situation: the target jumps 24 px in the image between two frames,
// four times C2's far range R = 6. Full resolution alone cannot follow; the coarse-to-
// fine search can, and the constant-velocity prediction then carries a steady motion.
TEST(ModelTracker, CoarseToFineFollowsAJumpBeyondTheSearchRange) {
  const World w = MakeWorld();
  const SE3 truth = CameraLookingAt(Vec3(0.0, 0.0, 0.9), Vec3(0, 0, 0));
  const double m_per_px = 0.9 / Camera().fx;
  auto shifted = [&](double px) { return SE3(truth.rotation(), truth.translation() + Vec3(px * m_per_px, 0, 0)); };
  const cv::Mat image = Render(w, truth, 2);
  for (const int levels : {0, 2}) {
    ModelTrackerConfig config;
    config.levels = PresetC2(models::BuildSatelliteFarModel(w.params), models::BuildSatelliteNearModel(w.params));
    config.pyramid_levels = levels;
    config.modality_options["edge"]["acquisition_pyramid_levels"] =
        0;  // the per-frame search, not the first frame's from a prior
    auto tracker = ModelTracker::Create(config, Camera(), &w.scene);
    ASSERT_TRUE(tracker);
    tracker->Initialize(shifted(24.0));  // the previous frame's pose: 24 px to the side
    const TrackResult r = tracker->Track(image);
    const double err_px = (r.cMo.translation() - truth.translation()).head<2>().norm() / m_per_px;  // lateral
    std::printf("pyramid levels %d: error after one frame %.2f px (found %d/%d)\n", levels, err_px, FoundOf(r),
                SitesOf(r));
    if (levels == 0) {
      EXPECT_GT(err_px, 5.0);
    } else {
      EXPECT_TRUE(r.target_found);
      EXPECT_LT(err_px, 0.5);
    }
  }
  // Constant velocity: a 20 px first step, then a steady 30 px/frame (beyond what the
  // pyramid alone covers) that the prediction carries.
  ModelTrackerConfig config;
  config.levels = PresetC2(models::BuildSatelliteFarModel(w.params), models::BuildSatelliteNearModel(w.params));
  config.pyramid_levels = 2;
  config.constant_velocity = true;
  config.modality_options["edge"]["acquisition_pyramid_levels"] = 0;
  auto tracker = ModelTracker::Create(config, Camera(), &w.scene);
  ASSERT_TRUE(tracker);
  tracker->Initialize(shifted(-50.0));
  for (int k = -1; k <= 2; ++k) {
    const SE3 pose = shifted(30.0 * k);
    const TrackResult r = tracker->Track(Render(w, pose, 1));
    EXPECT_TRUE(r.target_found) << k;
    EXPECT_LT((r.cMo.translation() - pose.translation()).head<2>().norm() / m_per_px, 0.5) << k;
  }
}

// The first frame's search from an uncertain prior: from 2 % / 3 deg off the
// truth in ten random directions at 1.2 m, the first frame lands within the nominal
// accuracy every time; without it (the per-frame search only) some starts stay off.
TEST(ModelTracker, FirstFrameSearchPullsInATwoPercentThreeDegreePrior) {
  const World w = MakeWorld();
  const SE3 truth = CameraLookingAt(Vec3(0.3, 0.1, 1.15), Vec3(0, 0, 0));
  const cv::Mat image = Render(w, truth, 2);
  const core::InitialPoseError error{.translation_pct = 2.0, .rotation_deg = 3.0, .seed = 7};
  int off_without = 0;
  for (const int acquisition : {2, 0}) {
    ModelTrackerConfig config;
    config.levels = PresetC2(models::BuildSatelliteFarModel(w.params), models::BuildSatelliteNearModel(w.params));
    config.modality_options["edge"]["acquisition_pyramid_levels"] = acquisition;
    for (std::uint64_t draw = 0; draw < 10; ++draw) {
      auto tracker = ModelTracker::Create(config, Camera(), &w.scene);
      ASSERT_TRUE(tracker);
      tracker->Initialize(core::PerturbPose(truth, error, draw));
      const TrackResult r = tracker->Track(image);
      const Vec3 dt_pct = 100.0 * (r.cMo.translation() - truth.translation()) / truth.translation().norm();
      const double rot_deg = core::LogSO3(r.cMo.rotation() * truth.rotation().transpose()).norm() / core::kDeg;
      const bool within = r.target_found && std::abs(dt_pct.x()) < 0.04 && std::abs(dt_pct.y()) < 0.04 &&
                          std::abs(dt_pct.z()) < 0.25 && rot_deg < 1.0;
      if (acquisition > 0) {
        EXPECT_TRUE(within) << "draw " << draw << ": " << dt_pct.transpose() << " %, " << rot_deg << " deg";
      } else {
        off_without += within ? 0 : 1;
      }
    }
  }
  EXPECT_GE(off_without, 3);
}

// Re-initialisation from 2D-3D correspondences after a loss: eight mock-up corners
// clicked with 0.5 px of noise give a start pose the edge tracker then refines.
TEST(ModelTracker, ReinitialisesFromCorrespondencesBySolvePnP) {
  const World w = MakeWorld();
  ModelTrackerConfig config;
  config.levels = PresetC1(models::BuildSatelliteDetailedModel(w.params));
  auto tracker = ModelTracker::Create(config, Camera(), &w.scene);
  ASSERT_TRUE(tracker);
  const SE3 truth = CameraLookingAt(Vec3(0.1, -0.06, 0.55), Vec3(0, 0, 0));
  const models::LineModel detailed = models::BuildSatelliteDetailedModel(w.params);
  std::vector<Vec3> points;
  std::vector<Vec2> pixels;
  unsigned seed = 7;
  auto noise = [&] { return 0.5 * (((seed = seed * 1103515245u + 12345u) >> 8) % 2001 / 1000.0 - 1.0); };
  for (int i = 0; i < 8; ++i) {  // the bus box corners and wing tips
    const Vec3 X = detailed.points[i];
    const auto p = Camera().ProjectPoint(truth * X);
    ASSERT_TRUE(p);
    points.push_back(X);
    pixels.push_back(*p + Vec2(noise(), noise()));
  }
  const auto start = tracker->InitializeFromCorrespondences(points, pixels);
  ASSERT_TRUE(start) << start.error();
  const auto e0 = core::PoseDifference(*start, truth);
  std::printf("solvePnP start: %.2f mm, %.3f deg\n", e0.translation_m * 1e3, e0.rotation_rad * 180 / M_PI);
  EXPECT_LT(e0.translation_m, 0.01);
  const TrackResult r = tracker->Track(Render(w, truth));
  ASSERT_TRUE(r.target_found);
  const auto e1 = core::PoseDifference(r.cMo, truth);
  std::printf("after one frame: %.3f mm, %.3f deg\n", e1.translation_m * 1e3, e1.rotation_rad * 180 / M_PI);
  EXPECT_LT(e1.translation_m, 0.3e-3);
  EXPECT_LT(e1.rotation_rad * 180 / M_PI, 0.1);
  // Bad input is an error, not a pose.
  EXPECT_FALSE(tracker->InitializeFromCorrespondences({points.begin(), points.begin() + 3},
                                                      {pixels.begin(), pixels.begin() + 3}));
  std::vector<Vec2> wrong = pixels;
  std::swap(wrong[0], wrong[5]);
  std::swap(wrong[2], wrong[7]);
  EXPECT_FALSE(tracker->InitializeFromCorrespondences(points, wrong));  // mismatched clicks: large reprojection error
}

TEST(ModelTracker, BlackFramesNaNPosesAndEmptyViewsEndInLostThenFailed) {
  const World w = MakeWorld();
  ModelTrackerConfig config;
  config.levels = PresetC1(models::BuildSatelliteDetailedModel(w.params));
  auto tracker = ModelTracker::Create(config, Camera(), &w.scene);
  ASSERT_TRUE(tracker);
  const SE3 truth = CameraLookingAt(Vec3(0.0, -0.05, 0.6), Vec3(0, 0, 0));
  tracker->Initialize(truth);
  const cv::Mat black(480, 640, CV_8U, cv::Scalar(0));
  EXPECT_EQ(tracker->Track(black).status.state, core::TrackerState::kLost);
  EXPECT_EQ(tracker->Track(black).status.state, core::TrackerState::kLost);
  const TrackResult failed = tracker->Track(black);
  EXPECT_EQ(failed.status.state, core::TrackerState::kFailed);
  EXPECT_FALSE(failed.target_found);
  EXPECT_TRUE(failed.cMo.IsApprox(truth));  // the last good pose is kept
  // Re-acquisition (on by default): the next frame that shows the target, searched from the
  // last good pose and passing the start check, is NORMAL again.
  const TrackResult back = tracker->Track(Render(w, truth, 1));
  EXPECT_TRUE(back.reacquiring);
  EXPECT_TRUE(back.reacquired);
  EXPECT_EQ(back.status.state, core::TrackerState::kNormal);
  EXPECT_TRUE(back.cMo.IsApprox(truth, 1e-2));
  // Without it, FAILED is final until re-initialised (seed 001's state machine).
  config.reacquire = false;
  auto final_failed = ModelTracker::Create(config, Camera(), &w.scene);
  ASSERT_TRUE(final_failed);
  final_failed->Initialize(truth);
  for (int k = 0; k < 3; ++k) final_failed->Track(black);
  EXPECT_EQ(final_failed->Track(Render(w, truth, 1)).status.state, core::TrackerState::kFailed);
  tracker->Initialize(truth);
  EXPECT_TRUE(tracker->Track(Render(w, truth, 1)).target_found);
  // A pose at NaN, and a target behind the camera: reported, not a crash.
  core::Mat3 R = core::Mat3::Identity();
  tracker->Initialize(SE3(R, Vec3(std::nan(""), 0, 1)));
  EXPECT_FALSE(tracker->Track(Render(w, truth, 1)).target_found);
  tracker->Initialize(SE3(R, Vec3(0, 0, -1)));
  EXPECT_EQ(tracker->Track(Render(w, truth, 1)).status.state, core::TrackerState::kLost);
  // The target far outside the view: no sites.
  tracker->Initialize(SE3(R, Vec3(5.0, 0, 1)));
  const TrackResult away = tracker->Track(Render(w, truth, 1));
  EXPECT_FALSE(away.target_found);
  EXPECT_EQ(SitesOf(away), 0);
}

}  // namespace
}  // namespace homing::tracker::edge
