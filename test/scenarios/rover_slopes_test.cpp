// Seed 001 Table II in short: one trial on flat ground and one on a steep incline with
// heavy slip; the slip drawn is measured back, and the wheel odometry's drift follows it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "homing/scenarios/rover_slopes.hpp"

namespace homing::scenarios {
namespace {

TEST(RoverSlopes, SlipShowsAsOdometryDriftAndEveryTrialIsScored) {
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
  const auto run = RunRoverSlopes(c);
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
}

}  // namespace
}  // namespace homing::scenarios
