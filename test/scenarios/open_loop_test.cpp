// Short versions of scenarios/rendezvous/nominal.yaml against ground truth: every frame
// tracked, and the errors (seed 004's measure, % of distance and degrees) within the accuracy
// targets, half the seed's own results: x, y < 0.04 %, z < 0.25 %, rotation < 1 deg.
#include <gtest/gtest.h>

#include "homing/core/so3.hpp"
#include "scenario_config.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <optional>

#include "homing/core/cahv_camera.hpp"
#include "homing/scenarios/open_loop.hpp"
#include "homing/scenarios/scenario_file.hpp"

#include "test_dir.hpp"

namespace homing::scenarios {
namespace {

// A shipped scenario of scenarios/rendezvous/ (name without .yaml); a failure to load is
// the test's failure, with the reader's message.
std::optional<OpenLoopConfig> Shipped(const std::string& name) {
  auto loaded = LoadScenario(std::string(HOMING_SOURCE_DIR) + "/scenarios/rendezvous/" + name + ".yaml");
  if (!loaded) {
    ADD_FAILURE() << loaded.error().ToString();
    return std::nullopt;
  }
  return testutil::ConfigOf<OpenLoopConfig>(*loaded);
}

OpenLoopConfig ShortNominal() {
  OpenLoopConfig c = Shipped("nominal").value_or(OpenLoopConfig{});
  c.start_distance_m = 0.70;  // the last 5 s of the first translation
  c.max_frames = 45;
  return c;
}

TEST(OpenLoop, TrajectoryFollowsTheThreePhases) {
  const auto shipped = Shipped("nominal");
  ASSERT_TRUE(shipped);
  const OpenLoopConfig& c = *shipped;
  const auto start = ApproachPose(c, 0.0);
  ASSERT_TRUE(start);
  EXPECT_NEAR(start->cMo.translation().norm(), 1.56, 1e-12);
  EXPECT_EQ(start->phase, "first_translation");
  // 0.94 m at 0.015 m/s: the fly-around starts at 62.7 s, 0.62 m from the centre.
  const auto fly = ApproachPose(c, 63.0);
  ASSERT_TRUE(fly);
  EXPECT_EQ(fly->phase, "fly_around");
  EXPECT_NEAR(fly->cMo.translation().norm(), 0.62, 1e-12);
  const double t_end = (1.56 - 0.62) / 0.015 + 0.62 * 35.0 * M_PI / 180.0 / 0.015 + (0.62 - 0.135) / 0.015;
  const auto last = ApproachPose(c, t_end - 1e-6);
  ASSERT_TRUE(last);
  EXPECT_EQ(last->phase, "final_translation");
  EXPECT_NEAR(last->cMo.translation().norm(), 0.135, 1e-6);
  // On the docking axis at the end: the camera looks straight down -z of the mock-up.
  EXPECT_NEAR((last->cMo.rotation().transpose() * core::Vec3::UnitZ()).z(), -1.0, 1e-9);
  EXPECT_FALSE(ApproachPose(c, t_end + 1.0));
}

// The targets, half the seed's errors: x, y < 0.04 %, z < 0.25 % of the distance,
// rotation < 1 deg on every axis, on every frame.
TEST(OpenLoop, ShortNominalTracksEveryFrameWithinTheTargets) {
  const auto run = RunOpenLoop(ShortNominal());
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->frames.size(), 45u);
  const auto j = nlohmann::json::parse(OpenLoopSummaryJson(*run));
  std::printf("%s\n", j["error"].dump().c_str());
  EXPECT_EQ(j["tracked_frames"], 45);
  EXPECT_LT(j["error"]["x_pct"]["max"].get<double>(), 0.04);
  EXPECT_LT(j["error"]["y_pct"]["max"].get<double>(), 0.04);
  EXPECT_LT(j["error"]["z_pct"]["max"].get<double>(), 0.25);
  for (const char* r : {"rot_x_deg", "rot_y_deg", "rot_z_deg"}) EXPECT_LT(j["error"][r]["max"].get<double>(), 1.0) << r;
}

void ExpectWithinTargets(const OpenLoopRun& run) {
  const auto j = nlohmann::json::parse(OpenLoopSummaryJson(run));
  std::printf("%s\n", j["error"].dump().c_str());
  EXPECT_EQ(j["tracked_frames"], run.frames.size());
  EXPECT_LT(j["error"]["x_pct"]["max"].get<double>(), 0.04);
  EXPECT_LT(j["error"]["y_pct"]["max"].get<double>(), 0.04);
  EXPECT_LT(j["error"]["z_pct"]["max"].get<double>(), 0.25);
  for (const char* r : {"rot_x_deg", "rot_y_deg", "rot_z_deg"}) EXPECT_LT(j["error"][r]["max"].get<double>(), 1.0) << r;
}

// The imperfect start, a short version of its 100-start Monte Carlo
// (scenarios/rendezvous/initial_error.yaml): from 2 % / 3 deg off the truth in random
// directions, every start converges to the nominal accuracy (x, y < 0.04 %, z < 0.25 %,
// rotation < 1 deg) within 15 frames and stays there.
TEST(OpenLoop, StartsTwoPercentAndThreeDegreesOffConvergeWithinFifteenFrames) {
  OpenLoopConfig c = ShortNominal();
  c.max_frames = 18;
  c.initial_error = {.translation_pct = 2.0, .rotation_deg = 3.0, .seed = 3};
  c.monte_carlo_starts = 24;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_TRUE(run->monte_carlo);
  ASSERT_EQ(run->monte_carlo->starts.size(), 24u);
  for (const StartOutcome& s : run->monte_carlo->starts) {
    EXPECT_TRUE(s.converged) << "draw " << s.draw << " frames to converge " << s.frames_to_converge;
    EXPECT_TRUE(WithinNominalAccuracy(s.last)) << "draw " << s.draw;
  }
  const auto j = nlohmann::json::parse(OpenLoopSummaryJson(*run));
  EXPECT_EQ(j["initial_error_monte_carlo"]["converged"], 24);
  // Draw 0 is the run's own start, and the starts really were off by the exact error.
  EXPECT_EQ(run->frames.front().tracked, run->monte_carlo->starts.front().last.tracked);
  const core::SE3 truth = ApproachPose(c, 0.0)->cMo;
  for (std::uint64_t draw : {0u, 5u}) {
    const core::SE3 start = core::PerturbPose(truth, c.initial_error, draw);
    EXPECT_NEAR((start.translation() - truth.translation()).norm(), 0.02 * 0.70, 1e-9);
    EXPECT_NEAR(core::LogSO3(start.rotation() * truth.rotation().transpose()).norm(), 3.0 * core::kDeg, 1e-9);
  }
}

// The acquisition (scenarios/rendezvous/acquisition.yaml, short): from coarse priors
// (range 20 %, attitude 30 deg, bearing anywhere in the image) at 1.56 m, every start
// acquires to the nominal accuracy on its first frame and the acquisition says so.
TEST(OpenLoop, CoarsePriorsAtTheStartAcquireToTheNominalAccuracy) {
  auto shipped = Shipped("acquisition");
  ASSERT_TRUE(shipped);
  OpenLoopConfig c = *shipped;
  ASSERT_TRUE(c.coarse_prior);
  EXPECT_DOUBLE_EQ(c.coarse_prior->attitude_deg, 30.0);
  c.max_frames = 3;
  c.monte_carlo_starts = 8;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_TRUE(run->monte_carlo);
  for (const StartOutcome& s : run->monte_carlo->starts) {
    EXPECT_EQ(s.frames_to_converge, 0) << "draw " << s.draw;
    EXPECT_TRUE(s.self_acquired) << "draw " << s.draw;
    EXPECT_GT(s.acquire_ms, 0.0);
    EXPECT_GT(s.hypotheses, 1000);
  }
  const auto j = nlohmann::json::parse(OpenLoopSummaryJson(*run));
  EXPECT_EQ(j["initial_error_monte_carlo"]["converged"], 8);
  EXPECT_EQ(j["initial_error_monte_carlo"]["self_reported_acquired"], 8);
}

// The health on a bad start: from 5 % / 5 deg (beyond the 2 % / 3 deg the search is
// built for) some starts lock onto a wrong pose; none of them reports NORMAL while wrong
// (the start check sends them to LOST, then FAILED), and the rest converge.
TEST(OpenLoop, WrongLocksFromABadStartAreNeverReportedNormal) {
  OpenLoopConfig c = ShortNominal();
  c.start_distance_m = 1.56;
  c.max_frames = 6;
  c.initial_error = {.translation_pct = 5.0, .rotation_deg = 5.0, .seed = 1};
  c.monte_carlo_starts = 40;  // draws 15 and 39 locked wrongly before the start check
  c.converge_within_frames = 6;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  int wrong = 0;
  for (const StartOutcome& s : run->monte_carlo->starts) {
    if (s.converged) continue;
    ++wrong;
    EXPECT_NE(s.last.state, FrameState::kNormal) << "draw " << s.draw;
  }
  EXPECT_GE(wrong, 1);
  EXPECT_LE(wrong, 3);
}

// The imperfect camera (scenarios/rendezvous/realistic.yaml, short): through the
// distorted, defocused, motion-blurred renders and a calibration 0.5 % / 2 px / 10 % k1
// off, from a 2 % / 3 deg start, every frame is tracked and the error is the calibration's
// own geometric bias (x: -2 px / fx, z: +0.5 % from the longer focal length) within the
// nominal accuracy (0.04 %, 0.25 %), rotation < 1 deg, health never NORMAL while wrong.
TEST(OpenLoop, RealisticCameraErrorIsTheCalibrationsBiasWithinTheNominalAccuracy) {
  auto shipped = Shipped("realistic");
  ASSERT_TRUE(shipped);
  OpenLoopConfig c = *shipped;
  c.start_distance_m = 0.70;
  c.max_frames = 30;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  const auto world = MakeOpenLoopWorld(c);
  ASSERT_TRUE(world);
  const double fx = world->camera().As<core::PinholeCamera>()->fx;
  const double bias_x_pct = -100.0 * c.imperfect_camera.calibration.principal_point_px.x() / fx;
  for (const FrameRecord& f : run->frames) {
    EXPECT_TRUE(f.tracked) << f.index;
    EXPECT_NEAR(f.err_pct[0], bias_x_pct, 0.04) << f.index;
    EXPECT_NEAR(f.err_pct[1], 0.0, 0.04) << f.index;
    EXPECT_NEAR(f.err_pct[2], c.imperfect_camera.calibration.focal_pct, 0.25) << f.index;
    for (int a = 0; a < 3; ++a) EXPECT_LT(std::abs(f.err_deg[a]), 1.0) << f.index;
  }
  EXPECT_EQ(nlohmann::json::parse(OpenLoopSummaryJson(*run))["false_confident_frames"], 0);
}

// illumination.yaml's first light change (7 s, frame 105) is found in the image
// alone, on that very frame, and the multi-model solution forces the near model from it;
// nothing before it is an event.
TEST(OpenLoop, IlluminationChangeIsDetectedFromTheImageOnItsFrame) {
  auto shipped = Shipped("illumination");
  ASSERT_TRUE(shipped);
  OpenLoopConfig c = *shipped;
  c.max_frames = 110;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->light_events.size(), 1u);
  EXPECT_EQ(run->light_events[0].frame, 105);
  EXPECT_EQ(run->light_events[0].level, "low");
  EXPECT_EQ(run->frames[104].level, 0);  // the far model until the event ...
  EXPECT_EQ(run->frames[105].level, 1);  // ... the near one from it
  for (const FrameRecord& f : run->frames) EXPECT_TRUE(f.tracked) << f.index;
}

// The health on a gradual excursion: in illumination.yaml's first low-light stretch
// the near model, forced at 1.4 m, ranges more than 1 % off on some frames (the seed's own
// z errors "at the beginning"); its covariance says so, and those frames are UNCERTAIN, not
// NORMAL, while the good-light frames before it stay NORMAL.
TEST(OpenLoop, ExcursionsInLowLightAreUncertainNotNormal) {
  auto shipped = Shipped("illumination");
  ASSERT_TRUE(shipped);
  OpenLoopConfig c = *shipped;
  c.max_frames = 200;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  int past = 0;
  for (const FrameRecord& f : run->frames) {
    EXPECT_TRUE(f.tracked) << f.index;
    if (f.index < 105) {
      EXPECT_EQ(f.state, FrameState::kNormal) << f.index;
    }
    past += std::hypot(f.err_pct[0], f.err_pct[1], f.err_pct[2]) > kFalseConfidentPct;
  }
  const auto j = nlohmann::json::parse(OpenLoopSummaryJson(*run));
  std::printf("low light: %d frames past 1 %%, %d uncertain, %d within the bound\n", past,
              j["uncertain_frames"].get<int>(), j["uncertain_within_bound_frames"].get<int>());
  EXPECT_GE(past, 5);                         // the stretch does go past the bound ...
  EXPECT_EQ(j["false_confident_frames"], 0);  // ... and no such frame says NORMAL
}

// singular.yaml's fly-around (seed 004 IV.C.2: wings edge-on), from its start at 0.62 m:
// with KLT points beside the edges (the shipped setting) rotation about y stays within
// 1 deg (measured 0.53; edges alone 2.6 deg, 18 frames past 2 deg) and no frame is
// NORMAL while wrong; position within seed 004's results (x, y < 0.25 %, z < 1 %).
TEST(OpenLoop, SingularFlyAroundWithKltPointsStaysWithinTheBound) {
  auto shipped = Shipped("singular");
  ASSERT_TRUE(shipped);
  OpenLoopConfig c = *shipped;
  ASSERT_EQ(c.modalities, (std::vector<std::string>{"edge", "klt"}));
  c.start_distance_m = c.flyaround_distance_m;
  c.max_frames = 385;  // the fly-around's 378 frames and the final translation's first
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  const auto j = nlohmann::json::parse(OpenLoopSummaryJson(*run));
  std::printf("singular fly-around: %s\n", j["error"].dump().c_str());
  EXPECT_EQ(j["tracked_frames"], 385);
  EXPECT_EQ(j["false_confident_frames"], 0);
  EXPECT_LT(j["error"]["rot_y_deg"]["max"].get<double>(), 1.0);
  for (const char* axis : {"rot_x_deg", "rot_z_deg"}) EXPECT_LT(j["error"][axis]["max"].get<double>(), 1.0) << axis;
  EXPECT_LT(j["error"]["x_pct"]["max"].get<double>(), 0.25);
  EXPECT_LT(j["error"]["y_pct"]["max"].get<double>(), 0.25);
  EXPECT_LT(j["error"]["z_pct"]["max"].get<double>(), 1.0);
}

// The final translation through C2's switch from the far to the near model (0.43 m, left
// 0.02 m below it).
TEST(OpenLoop, ShortFinalTranslationThroughTheModelSwitch) {
  OpenLoopConfig c = ShortNominal();
  c.start_distance_m = c.flyaround_distance_m = 0.45;
  c.approach_angle_deg = 0.0;
  c.final_distance_m = 0.39;
  c.max_frames = 0;  // the whole 4 s
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_GE(run->frames.size(), 55u);
  EXPECT_EQ(run->model_switches, 1);
  EXPECT_EQ(run->frames.front().model, "far");
  EXPECT_EQ(run->frames.back().model, "near");
  ExpectWithinTargets(*run);
}

// 1.0 to 0.96 m, where the wing tips have left the image and the range rests on the bus,
// the antenna rims and the wings' width: the stretch whose frames reached z 0.27 % when the
// renderer antialiased on a regular grid (coherent quarter-pixel edge errors).
TEST(OpenLoop, ApproachAtOneMetreWithTheWingTipsOutOfViewStaysWithinTheTargets) {
  OpenLoopConfig c = ShortNominal();
  c.start_distance_m = 1.0;
  c.max_frames = 45;
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  EXPECT_EQ(run->frames.front().model, "far");
  ExpectWithinTargets(*run);
}

// nominal_cahvor.yaml: rendered and tracked through a CAHVOR camera whose decentred barrel
// distortion moves the image corners by more than 10 px; the same targets as the pinhole.
TEST(OpenLoop, ShortNominalThroughACahvorCameraMeetsTheSameTargets) {
  auto shipped = Shipped("nominal_cahvor");
  ASSERT_TRUE(shipped);
  OpenLoopConfig c = *shipped;
  c.start_distance_m = 0.70;
  c.max_frames = 45;
  const auto world = MakeOpenLoopWorld(c);
  ASSERT_TRUE(world) << world.error().ToString();
  ASSERT_NE(world->camera().As<core::CahvorCamera>(), nullptr);
  // The corner ray of the ideal pinhole lands well inside the corner through this lens.
  const core::Vec3 corner_ray((0.0 - 319.5) / 879.5045970597581, (0.0 - 239.5) / 879.5045970597581, 1.0);
  const auto corner = world->camera().ProjectPoint(corner_ray);
  ASSERT_TRUE(corner);
  EXPECT_GT(corner->norm(), 10.0);
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->frames.size(), 45u);
  ExpectWithinTargets(*run);
}

// Edges and KLT points on the model's faces (ViSP's EDGE+KLT hybrid): every frame within
// the targets, with the points in the update.
TEST(OpenLoop, ShortNominalWithEdgesAndKltPointsMeetsTheTargets) {
  OpenLoopConfig c = ShortNominal();
  c.modalities = {"edge", "klt"};
  const auto run = RunOpenLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  int with_points = 0;
  for (const FrameRecord& f : run->frames) with_points += f.klt_points >= 20;
  EXPECT_GE(with_points, 40);  // all but the first frames (points are detected after frame 0)
  ExpectWithinTargets(*run);
}

TEST(OpenLoop, WritesAnOverlayVideoOfEveryFrame) {
  OpenLoopConfig c = ShortNominal();
  c.max_frames = 12;
  const testutil::TestDir dir("overlay");
  const auto video = dir / "overlay.mp4";
  const auto run = RunOpenLoop(c, video);
  ASSERT_TRUE(run) << run.error().ToString();
  cv::VideoCapture in(video.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(in.isOpened());
  EXPECT_EQ(in.get(cv::CAP_PROP_FRAME_WIDTH), 640);
  EXPECT_EQ(in.get(cv::CAP_PROP_FRAME_HEIGHT), 480);
  int frames = 0;
  cv::Mat f;
  while (in.read(f)) ++frames;
  EXPECT_EQ(frames, 12);
  EXPECT_FALSE(std::filesystem::exists(dir / "overlay.partial.mp4"));
}

TEST(OpenLoop, BadConfigurationsAreRejected) {
  OpenLoopConfig c = ShortNominal();
  c.configuration = "C3";
  EXPECT_FALSE(RunOpenLoop(c));
  c = ShortNominal();
  c.final_distance_m = 0.01;  // inside the bus
  EXPECT_NE(c.Validate().error().ToString().find("final_distance_m"), std::string::npos);
}

}  // namespace
}  // namespace homing::scenarios
