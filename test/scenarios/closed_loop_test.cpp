// A short closed-loop rendezvous, every stage real (render, edge tracker C2, 2 1/2 D servo,
// Viper 850 on its rail, DLS joint velocities at 15 Hz): it converges through the three
// phases to within 1 mm and 0.5 deg of the docking pose of this short run (checked
// against the ground truth, not the tracker), no joint limit hit, the target always in
// view. The same with PBVS and IBVS.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "homing/scenarios/closed_loop.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "scenario_config.hpp"

#include "closed_loop_checks.hpp"
#include "test_dir.hpp"
#include "text_file.hpp"

namespace homing::scenarios {
namespace {

ClosedLoopConfig Short(const std::string& law) {
  auto loaded = LoadScenario(std::string(HOMING_SOURCE_DIR) + "/scenarios/closed_loop/strong_light.yaml");
  EXPECT_TRUE(loaded) << loaded.error().ToString();
  ClosedLoopConfig c = testutil::ConfigOf<ClosedLoopConfig>(*loaded);
  c.law = law;
  c.start_distance_m = 0.70;
  c.approach_angle_deg = 8.0;
  c.flyaround_distance_m = 0.62;
  c.final_distance_m = 0.50;
  c.max_speed_space_m_s = 1.0;  // 37.5 mm/s in the lab: a short test
  c.max_rotation_deg_s = 10.0;
  c.max_time_s = 60.0;
  return c;
}

TEST(ClosedLoop, ConvergesThroughTheThreePhases) {
  for (const std::string law : {"2.5d", "pbvs", "ibvs"}) {
    const auto run = RunClosedLoop(Short(law));
    ASSERT_TRUE(run) << run.error().ToString();
    const auto j = nlohmann::json::parse(ClosedLoopSummaryJson(*run));
    std::printf("%s: %s\n", law.c_str(), j["final_error"].dump().c_str());
    EXPECT_TRUE(run->converged) << law;
    ASSERT_EQ(run->phases.size(), 3u) << law;
    EXPECT_EQ(run->phases[1].name, "fly_around");
    EXPECT_LT(run->final_t_m, 1e-3) << law;
    EXPECT_LT(run->final_r_deg, 0.5) << law;
    EXPECT_EQ(run->joint_limit_violations, 0) << law;
    // The reported joint margin is the closest any frame's joints came to the rail's and
    // the arm's limits, and it is positive (no limit reached).
    ASSERT_EQ(j["joint_limits"].size(), 7u) << law;
    double margin = 0.5;
    for (const auto& f : run->frames) {
      for (int i = 0; i < 7; ++i) {
        const double lo = j["joint_limits"][i][0], hi = j["joint_limits"][i][1];
        margin = std::min(margin, std::min(f.q[i] - lo, hi - f.q[i]) / (hi - lo));
      }
    }
    EXPECT_NEAR(j["min_joint_margin"].get<double>(), margin, 1e-12) << law;
    EXPECT_GT(margin, 0.0) << law;
    EXPECT_TRUE(run->target_always_in_view) << law;
    EXPECT_EQ(j["tracked_frames"], j["frames"]) << law;
    testutil::ExpectPhasesEndOnConfidentFrames(*run);
    // The approach speed cap holds on every frame.
    for (const auto& f : run->frames) ASSERT_LE(f.v.head<3>().norm(), Short(law).max_speed_lab_m_s() + 1e-12);
  }
}

// the short closed loop under realistic.yaml's imperfections (distorted lens,
// defocus, motion blur, a calibration 0.5 % / 2 px / 10 % k1 off, a start 2 % and 3 deg
// off) still docks within 1 mm and 0.5 deg of the true docking pose, and the tracker's
// health never says NORMAL while its pose is wrong.
TEST(ClosedLoop, RealisticCameraAndStartStillDockWithinAMillimetre) {
  auto loaded = LoadScenario(std::string(HOMING_SOURCE_DIR) + "/scenarios/closed_loop/realistic.yaml");
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  const ClosedLoopConfig realistic = testutil::ConfigOf<ClosedLoopConfig>(*loaded);
  EXPECT_DOUBLE_EQ(realistic.imperfect_camera.calibration.focal_pct, 0.5);
  EXPECT_DOUBLE_EQ(realistic.imperfect_camera.calibration.k1_pct, 10.0);
  EXPECT_DOUBLE_EQ(realistic.initial_error.rotation_deg, 3.0);
  ClosedLoopConfig c = Short("2.5d");
  c.final_distance_m =
      realistic.final_distance_m;  // the calibration's bias grows with the distance: dock where it counts
  c.imperfect_camera = realistic.imperfect_camera;
  c.initial_error = realistic.initial_error;
  const auto run = RunClosedLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  const auto j = nlohmann::json::parse(ClosedLoopSummaryJson(*run));
  std::printf("realistic: %s\n", j["final_error"].dump().c_str());
  EXPECT_TRUE(run->converged);
  EXPECT_LT(run->final_t_m, 1e-3);
  EXPECT_LT(run->final_r_deg, 0.5);
  EXPECT_EQ(j["tracked_frames"], j["frames"]);
  EXPECT_EQ(j["false_confident_frames"], 0);
  testutil::ExpectPhasesEndOnConfidentFrames(*run);
}

// Seed 004's own start (1.56 m, 35 deg off the docking axis) in seed_approach.yaml's lab:
// the arm reaches it with room to move, tracks from the first frame and keeps the target
// in view (the first 3 s; the whole run is `homing run`'s, 7162 frames). A mock-up moved
// out of the arm's reach, or a bad lab field, is a clear error.
TEST(ClosedLoop, SeedApproachStartsOnTheSeedsApproachLineWithinReach) {
  auto loaded = LoadScenario(std::string(HOMING_SOURCE_DIR) + "/scenarios/closed_loop/seed_approach.yaml");
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  ClosedLoopConfig c = testutil::ConfigOf<ClosedLoopConfig>(*loaded);
  EXPECT_TRUE(c.mockup_position_m.isApprox(core::Vec3(0.45, 0.6, 2.2)));
  c.max_time_s = 3.0;
  const auto run = RunClosedLoop(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_GE(run->frames.size(), 45u);
  const core::SE3 oMc = run->frames.front().record.truth->pose.Inverse();
  EXPECT_NEAR(oMc.translation().norm(), 1.56, 0.01);
  EXPECT_NEAR(std::atan2(oMc.translation().x(), oMc.translation().z()) * 180 / M_PI, 35.0, 0.5);
  for (const auto& f : run->frames) ASSERT_TRUE(f.record.tracked) << f.record.t_s;
  EXPECT_TRUE(run->target_always_in_view);
  EXPECT_EQ(run->joint_limit_violations, 0);
  EXPECT_GT(run->min_joint_margin, 0.05);

  c.mockup_position_m = core::Vec3(2.5, 0.6, 2.2);
  const auto far = RunClosedLoop(c);
  ASSERT_FALSE(far);
  // Well-formed inputs with an unreachable goal: not "bad input" (exit 1, not 3).
  EXPECT_EQ(far.error().kind, core::ErrorKind::kUnreachable);
  EXPECT_NE(far.error().message().find("out of the arm's reach"), std::string::npos) << far.error().ToString();

  const testutil::TestDir dir("cl_lab");
  std::string text = testutil::Slurp(std::string(HOMING_SOURCE_DIR) + "/scenarios/closed_loop/seed_approach.yaml");
  text.replace(text.find("rail_length_m: 1.6"), 18, "rail_length_m: -1");
  std::ofstream(dir / "bad.yaml") << text;
  const auto bad = LoadScenario(dir / "bad.yaml");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().field, "lab.rail_length_m");
  EXPECT_GT(bad.error().line, 0);
}

// The arm is in the rendered lab scene; the run writes the chaser's overlay video and a
// third-person view, every 5th frame.
TEST(ClosedLoop, WritesTheChaserAndLabVideos) {
  ClosedLoopConfig c = Short("2.5d");
  c.max_time_s = 2.0;  // 31 frames
  const testutil::TestDir dir("cl_video");
  const auto run = RunClosedLoop(c, dir.path());
  ASSERT_TRUE(run) << run.error().ToString();
  for (const char* name : {"overlay.mp4", "lab.mp4"}) {
    cv::VideoCapture in((dir / name).string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(in.isOpened()) << name;
    int frames = 0;
    cv::Mat f;
    while (in.read(f)) ++frames;
    EXPECT_EQ(frames, (static_cast<int>(run->frames.size()) + 4) / 5) << name;
  }
}

TEST(ClosedLoop, BadConfigurationsAreRejected) {
  ClosedLoopConfig c = Short("2.5d");
  c.law = "magic";
  EXPECT_FALSE(RunClosedLoop(c));
  c = Short("2.5d");
  c.final_distance_m = 0.9;
  EXPECT_FALSE(RunClosedLoop(c));
}

}  // namespace
}  // namespace homing::scenarios
