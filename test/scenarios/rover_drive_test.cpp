// Seed 001 Table I on rendered images, in short: one closed-loop drive from 5 m to the
// 2 m goal with the flown tracker, and its dead-reckoned twin on the same draws. The
// tracker's approach error stays within the seed's eq. 5 bound (1 px of drift), the
// dead-reckoned one grows with the slip the wheels miss; the engineering data products
// are written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "homing/scenarios/rover_drive.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "scenario_config.hpp"
#include "test_dir.hpp"

namespace homing::scenarios {
namespace {

RoverDriveConfig ShortRoverDrive() {
  RoverDriveConfig c;
  c.base.world.terrain.size_m = 20.0;
  sim::RockPlacement rock;
  rock.rock.radii_m = core::Vec3(0.45, 0.65, 0.42);
  rock.rock.seed = 3;
  c.base.world.rocks = {rock};
  c.base.start_distance_m = 5.0;
  c.base.slip_mean = 0.05, c.base.slip_sigma = 0.01, c.base.heading_sigma_deg = 0.3;
  c.base.trackers = {FlownTracker()};
  c.runs = 1;
  return c;
}

TEST(RoverDrive, TrackingHoldsTheGoalWhereDeadReckoningDrifts) {
  const auto campaign = RunRoverDrive(ShortRoverDrive());
  ASSERT_TRUE(campaign) << campaign.error().ToString();
  ASSERT_EQ(campaign->runs.size(), 2u);
  const RoverDriveRun& flown = campaign->runs[0];
  const RoverDriveRun& none = campaign->runs[1];
  ASSERT_EQ(flown.tracker, "flown");
  ASSERT_EQ(none.tracker, "none");
  ASSERT_TRUE(flown.failure.empty()) << flown.failure;
  EXPECT_EQ(flown.designated_px, none.designated_px);  // the same pick, the same draws
  EXPECT_EQ(flown.outcome, core::MissionOutcome::kReachedGoal);
  EXPECT_TRUE(flown.tracked) << flown.final_error_surface_cm << " cm on the surface";
  // The goal from the tracked target: the true distance within 3 cm of it, and the target
  // known within seed 001 eq. 5's 3-sigma bound for 1 px of drift (1.6 cm here).
  EXPECT_NEAR(flown.final_distance_m, 2.0, 0.03);
  EXPECT_LT(flown.final_target_error_cm, 100.0 * campaign->budget.TrackingError(1.0));
  // Dead reckoning: 5 % slip over ~2.6 m ends ~13 cm short, and the target error with it.
  EXPECT_GT(none.final_distance_m, 2.08);
  EXPECT_GT(none.final_target_error_cm, 5.0 * flown.final_target_error_cm);
  EXPECT_GT(none.odometry_drift_pct, 3.0);
  // Every stop logged; the tracker's 3-D estimate at each stop against the truth.
  ASSERT_GE(flown.stops.size(), 7u);
  for (const auto& s : flown.stops) {
    EXPECT_EQ(s.update.status.state, core::TrackerState::kNormal) << s.update.loss;
    EXPECT_LT(s.target_error_cm, 100.0 * campaign->budget.designation_error_m);
  }
  EXPECT_LT(campaign->designation_error_cm_rms, 100.0 * campaign->budget.designation_error_m);
  ASSERT_EQ(campaign->table.size(), 2u);
  EXPECT_EQ(campaign->table[0].tracked, 1);
  EXPECT_EQ(campaign->table[1].tracked, 0);

  const testutil::TestDir dir("rover_drive");
  ASSERT_TRUE(WriteRoverDriveOutputs(*campaign, dir.path()));
  for (const char* f :
       {"summary.json", "runs.csv", "stops.csv", "designation.png", "final_flown.png", "subframes_flown.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream csv(dir / "stops.csv");
  std::string header, row;
  std::getline(csv, header), std::getline(csv, row);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_NE(header.find("target_error_cm"), std::string::npos);
  const auto j = nlohmann::json::parse(RoverDriveSummaryJson(*campaign));
  EXPECT_EQ(j["kind"], "rover_drive");
  EXPECT_EQ(j["table"][0]["tracker"], "flown");
  EXPECT_TRUE(j["table"][0]["approach_error_cm"].contains("3sigma"));
}

TEST(RoverDrive, ScenarioFileErrorsNameTheField) {
  const testutil::TestDir dir("rover_drive_yaml");
  auto load = [&](const std::string& text) {
    std::ofstream(dir / "s.yaml") << text;
    return LoadScenario(dir / "s.yaml");
  };
  auto ok = load("kind: rover_drive\ndrive:\n  runs: 3\n  goal_distance_m: 2.5\n");
  ASSERT_TRUE(ok) << ok.error().ToString();
  const auto& c = testutil::ConfigOf<RoverDriveConfig>(*ok);
  EXPECT_EQ(c.runs, 3);
  EXPECT_EQ(c.goal_distance_m, 2.5);
  ASSERT_EQ(c.base.trackers.size(), 1u);  // flown alone by default
  EXPECT_EQ(c.base.trackers[0].name, "flown");
  auto runs = load("kind: rover_drive\ndrive:\n  runs: 0\n");
  ASSERT_FALSE(runs);
  EXPECT_EQ(runs.error().field, "drive.runs");
  EXPECT_EQ(runs.error().line, 3);
  auto goal = load("kind: rover_drive\nmotion:\n  start_distance_m: 3\ndrive:\n  goal_distance_m: 2.8\n");
  ASSERT_FALSE(goal);
  EXPECT_EQ(goal.error().field, "drive.goal_distance_m");
  auto typo = load("kind: rover_drive\ndrive:\n  goal_m: 2\n");
  ASSERT_FALSE(typo);
  EXPECT_EQ(typo.error().field, "drive.goal_m");
  auto peers = load("kind: rover_drive\npeers:\n  - {name: k, type: kcf}\n");
  ASSERT_FALSE(peers);
  EXPECT_EQ(peers.error().field, "peers");
  // The pose estimator and its VO settings, each error at its own field.
  auto vo = load("kind: rover_drive\npose_estimator: vo\nvo:\n  min_inliers: 30\n");
  ASSERT_TRUE(vo) << vo.error().ToString();
  EXPECT_EQ(testutil::ConfigOf<RoverDriveConfig>(*vo).base.pose_estimator, RoverConfig::PoseEstimator::kVisualOdometry);
  EXPECT_EQ(testutil::ConfigOf<RoverDriveConfig>(*vo).base.vo.min_inliers, 30);
  auto estimator = load("kind: rover_drive\npose_estimator: visual\n");
  ASSERT_FALSE(estimator);
  EXPECT_EQ(estimator.error().field, "pose_estimator");
  auto score = load("kind: rover_drive\npose_estimator: vo\nvo:\n  min_inliers: 30\n  stereo_min_score: 3\n");
  ASSERT_FALSE(score);
  EXPECT_EQ(score.error().field, "vo.stereo_min_score");
  EXPECT_EQ(score.error().line, 5);
  // The pair VO runs on, the hazcams' mounting and the VO stops between the stops.
  auto hazcams = load(
      "kind: rover_drive\npose_estimator: vo\nvo_cameras: hazcams\nhazcam: {tilt_deg: 30}\n"
      "vo:\n  stereo_min_range_m: 0.4\n");
  ASSERT_TRUE(hazcams) << hazcams.error().ToString();
  const RoverConfig& h = testutil::ConfigOf<RoverDriveConfig>(*hazcams).base;
  EXPECT_EQ(h.vo_cameras, RoverConfig::VoCameras::kHazcams);
  EXPECT_EQ(h.hazcam.tilt_deg, 30.0);
  EXPECT_EQ(h.vo.stereo.match.min_range_m, 0.4);
  auto cameras = load("kind: rover_drive\nvo_cameras: mastcams\n");
  ASSERT_FALSE(cameras);
  EXPECT_EQ(cameras.error().field, "vo_cameras");
  auto tilt = load("kind: rover_drive\nhazcam:\n  width_px: 640\n  tilt_deg: 95\n");
  ASSERT_FALSE(tilt);
  EXPECT_EQ(tilt.error().field, "hazcam.tilt_deg");
  EXPECT_EQ(tilt.error().line, 4);
  auto step = load("kind: rover_drive\nvo_step_m: -1\n");
  ASSERT_FALSE(step);
  EXPECT_EQ(step.error().field, "vo_step_m");
  auto between = load("kind: rover_drive\nvo_step_m: 0.5\n");  // the drive takes VO pairs at its stops only
  ASSERT_FALSE(between);
  EXPECT_EQ(between.error().field, "vo_step_m");
  auto near = load("kind: rover_drive\nvo:\n  stereo_min_range_m: 0.001\n");
  ASSERT_FALSE(near);
  EXPECT_EQ(near.error().field, "vo.stereo_min_range_m");
}

// the same drive on visual odometry (the navcam pair of each stop against the
// last): its pose holds through the 5 % slip the wheels miss, the dead-reckoned twin
// (no images) does not.
TEST(RoverDrive, VisualOdometryHoldsThePoseThroughSlip) {
  RoverDriveConfig c = ShortRoverDrive();
  c.base.pose_estimator = RoverConfig::PoseEstimator::kVisualOdometry;
  const auto campaign = RunRoverDrive(c);
  ASSERT_TRUE(campaign) << campaign.error().ToString();
  const RoverDriveRun& flown = campaign->runs[0];
  ASSERT_TRUE(flown.failure.empty()) << flown.failure;
  EXPECT_EQ(flown.outcome, core::MissionOutcome::kReachedGoal);
  ASSERT_GE(flown.vo_steps, 6);
  EXPECT_EQ(flown.vo_converged, flown.vo_steps);
  EXPECT_LT(flown.odometry_drift_pct, 1.0);
  EXPECT_GT(campaign->runs[1].odometry_drift_pct, 3.0);
  EXPECT_NEAR(flown.final_distance_m, 2.0, 0.03);
  const auto j = nlohmann::json::parse(RoverDriveSummaryJson(*campaign));
  EXPECT_EQ(j["pose_estimator"], "vo");
  EXPECT_LT(j["vo"]["drift_pct_mean"].get<double>(), 1.0);
}

}  // namespace
}  // namespace homing::scenarios
