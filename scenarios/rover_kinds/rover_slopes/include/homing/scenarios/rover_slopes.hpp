#pragma once
// Seed 001 section 5.5 and Table II: visual tracking on the four terrain types (flat,
// shallow 6-10 deg and steep 15-20 deg inclines, an oblique path across a slope), with
// the slip each brings (up to 100 % on steep hills). Each trial is a straight traverse
// at the rock (base's motion, usually 10 % steps) on its terrain with its own seed and
// slip; a configuration fails a trial when any of its targets is not tracked (FAILED,
// or its final estimate more than 1 cm off). The pose estimate is wheel odometry and the
// IMU (visual odometry is a later issue's), so slip shows as odometry drift.
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/models/terrain.hpp"
#include "homing/scenarios/rover.hpp"

namespace homing::scenarios {

struct SlopeTerrain {
  models::TerrainType type = models::TerrainType::kFlat;
  double slope_deg = 0.0;  // 0: the type's default
  int trials = 1;
  double slip_mean = 0.0, slip_sigma = 0.02;  // per step, clamped to [0, 1]
};

struct RoverSlopesConfig {
  std::string name = "slopes";
  RoverConfig base;  // world (its terrain type replaced), navcam, motion, targets, trackers
  std::vector<SlopeTerrain> terrains;

  std::expected<void, core::InputError> Validate() const;
};

struct SlopeTrialResult {
  models::TerrainType terrain = models::TerrainType::kFlat;
  int trial = 0;
  double slip_pct_mean = 0.0, slip_pct_max = 0.0, wheel_drift_pct = 0.0;
  double estimate_drift_pct = 0.0;  // the run's pose estimate (VO's with pose_estimator: vo)
  int vo_steps = 0, vo_converged = 0;
  std::vector<std::string> vo_failures;
  std::string not_run;  // why the trial could not run (e.g. too few targets fit): counted apart
  struct PerTracker {
    std::string tracker;
    int targets = 0, tracked = 0;
    std::string reason;  // why the trial failed ("" when it did not)
  };
  std::vector<PerTracker> trackers;
};

// Seed 001 Table II's row for one terrain and one configuration.
struct SlopeRow {
  models::TerrainType terrain = models::TerrainType::kFlat;
  std::string tracker;
  bool goal = false;  // the configuration the goal judges (goal_tracker)
  int trials = 0, failures = 0;
  int not_run = 0;  // trials that could not run (their reasons listed too)
  std::vector<std::string> reasons;
  double slip_pct_mean = 0.0, slip_pct_max = 0.0, wheel_drift_pct_mean = 0.0;
};

struct RoverSlopesRun {
  RoverSlopesConfig config;
  std::vector<SlopeTrialResult> trials;
  std::vector<SlopeRow> table;
};

std::expected<RoverSlopesRun, core::Error> RunRoverSlopes(const RoverSlopesConfig& config);
std::string RoverSlopesSummaryJson(const RoverSlopesRun& run);
// summary.json and trials.csv (one row per trial and configuration), atomically.
std::expected<void, std::string> WriteRoverSlopesOutputs(const RoverSlopesRun& run,
                                                         const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
