// Seed 001 Table II in short: one trial on flat ground and one on a steep incline with
// heavy slip; the slip drawn is measured back, and the wheel odometry's drift follows it.
#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "homing/scenarios/rover_slopes.hpp"

namespace homing::scenarios {
namespace {

RoverSlopesConfig ShortSlopes() {
  RoverSlopesConfig c;
  c.base.world.terrain.size_m = 20.0;
  sim::RockPlacement rock;
  rock.rock.radii_m = core::Vec3(0.45, 0.65, 0.42);
  rock.rock.seed = 3;
  c.base.world.rocks = {rock};
  c.base.start_distance_m = 6.0, c.base.end_distance_m = 3.5, c.base.step_fraction = 0.10;
  c.base.skips = {0};
  c.base.targets = 2;
  c.base.trackers = {DefaultRoverTrackers()[2]};  // flown
  c.terrains = {
      SlopeTerrain{.type = models::TerrainType::kFlat, .trials = 1, .slip_mean = 0.0, .slip_sigma = 0.01},
      SlopeTerrain{.type = models::TerrainType::kSteepIncline, .trials = 1, .slip_mean = 0.5, .slip_sigma = 0.1}};
  return c;
}

TEST(RoverSlopes, SlipShowsAsOdometryDriftAndEveryTrialIsScored) {
  const auto run = RunRoverSlopes(ShortSlopes());
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->trials.size(), 2u);
  const auto& flat = run->trials[0];
  const auto& steep = run->trials[1];
  EXPECT_LT(std::abs(flat.slip_pct_mean), 3.0);
  EXPECT_NEAR(steep.slip_pct_mean, 50.0, 15.0);  // 5 draws of N(50 %, 10 %)
  EXPECT_GT(steep.wheel_drift_pct, 5.0 * flat.wheel_drift_pct);
  EXPECT_GT(steep.wheel_drift_pct, 25.0);  // half of each commanded step never happened
  ASSERT_EQ(run->table.size(), 2u);
  EXPECT_EQ(run->table[0].trials, 1);
  EXPECT_EQ(run->table[0].failures, 0) << (run->table[0].reasons.empty() ? "" : run->table[0].reasons[0]);
  EXPECT_EQ(run->table[1].failures == 0, run->table[1].reasons.empty());
  const auto j = nlohmann::json::parse(RoverSlopesSummaryJson(*run));
  EXPECT_EQ(j["kind"], "rover_slopes");
  EXPECT_EQ(j["table"][1]["terrain"], "steep_incline");
  EXPECT_TRUE(j["wheel"].contains("drift_pct_mean"));
  EXPECT_EQ(j["pose_estimator"], "wheels_imu");
  EXPECT_FALSE(j.contains("vo"));
}

// visual odometry on the navcam pairs sees the slip the wheels miss. Seed 000
// quotes 2-3 % of the distance for its VO, the target is under 1 %, converged on at
// least 97 % of the steps (MER: 95-97 %).
TEST(RoverSlopes, VisualOdometryHoldsThePoseWhereTheWheelsSlip) {
  RoverSlopesConfig c = ShortSlopes();
  c.base.pose_estimator = RoverConfig::PoseEstimator::kVisualOdometry;
  const auto run = RunRoverSlopes(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->trials.size(), 2u);
  for (const auto& t : run->trials) {
    ASSERT_GT(t.vo_steps, 4);
    EXPECT_GE(t.vo_converged, 0.97 * t.vo_steps) << (t.vo_failures.empty() ? "" : t.vo_failures[0]);
    EXPECT_LT(t.estimate_drift_pct, 1.0);
  }
  const auto& steep = run->trials[1];
  EXPECT_GT(steep.wheel_drift_pct, 25.0);  // the twin on the same draws
  EXPECT_LT(steep.estimate_drift_pct, 0.02 * steep.wheel_drift_pct);
  const auto j = nlohmann::json::parse(RoverSlopesSummaryJson(*run));
  EXPECT_EQ(j["pose_estimator"], "vo");
  EXPECT_EQ(j["vo_cameras"], "navcams");
  EXPECT_LT(j["vo"]["drift_pct_max"].get<double>(), 1.0);
  EXPECT_GE(j["vo"]["converged_pct"].get<double>(), 97.0);
  EXPECT_GT(j["wheel"]["drift_pct_mean"].get<double>(), 10.0);
}

// VO on the body-fixed hazcam pair (wide, near field) with a VO pair at least
// every 0.4 m between the stops: the same targets on the steep trial's heavy slip.
TEST(RoverSlopes, HazcamVisualOdometryHoldsThePoseOnTheSteepIncline) {
  RoverSlopesConfig c = ShortSlopes();
  c.terrains.erase(c.terrains.begin());  // the steep trial
  c.base.pose_estimator = RoverConfig::PoseEstimator::kVisualOdometry;
  c.base.vo_cameras = RoverConfig::VoCameras::kHazcams;
  c.base.vo_step_m = 0.4;
  c.base.vo.stereo.match.min_range_m = 0.4;
  const auto run = RunRoverSlopes(c);
  ASSERT_TRUE(run) << run.error().ToString();
  ASSERT_EQ(run->trials.size(), 1u);
  const auto& steep = run->trials[0];
  std::printf("hazcam VO on the steep trial: %d of %d steps, drift %.3f %% (wheels %.1f %%)\n", steep.vo_converged,
              steep.vo_steps, steep.estimate_drift_pct, steep.wheel_drift_pct);
  EXPECT_GT(steep.vo_steps, 5);  // the stops' pairs and the ones between them
  EXPECT_GE(steep.vo_converged, 0.97 * steep.vo_steps) << (steep.vo_failures.empty() ? "" : steep.vo_failures[0]);
  EXPECT_LT(steep.estimate_drift_pct, 1.0);
  EXPECT_GT(steep.wheel_drift_pct, 25.0);
}

}  // namespace
}  // namespace homing::scenarios
