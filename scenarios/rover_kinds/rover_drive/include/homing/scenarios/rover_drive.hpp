#pragma once
// The closed-loop targeted drive on rendered images (seed 001 sections 4.1 and 5.4, seed
// 000 section 5): a scientist picks a pixel on a rock's face in the first left image at
// about start_distance_m; the flight-like tracker designates it by point stereo; then
// stop and track: point the mast at the predicted target, take a navcam stereo pair,
// track (the configuration under test), update the goal from the tracked target, step
// 10 % of the target distance toward it (core::DecideAtStop), until goal_distance_m. The
// pose estimate is wheel odometry with the IMU's attitude, which slip and heading noise
// fool. Each Monte-Carlo run (its own start, designation and slip draws) is repeated
// without tracking: the goal then stays where the designation put it and the rover dead
// reckons to it on the same draws. Seed 001 Table I, measured on images: the target
// approach error (estimated minus true target position in the rover frame) at the goal,
// with and without the tracker.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/stereo.hpp"
#include "homing/core/stop_and_track.hpp"
#include "homing/scenarios/rover.hpp"

namespace homing::scenarios {

struct RoverDriveConfig {
  std::string name = "drive";
  // world, navcam, motion.start_distance_m (rover to rock centre), slip and heading
  // noise, targets.rock, trackers (each flies its own runs).
  RoverConfig base;
  int runs = 8;
  double start_bearing_deg = 15.0;  // each run starts at a bearing in [-this, +this] off the rock's -x axis
  double goal_distance_m = 2.0;     // horizontal, rover to target (seed 001 5.4)
  double goal_tolerance_m = 0.01;
  double step_fraction = 0.10;  // of the target distance (seed 001 5.4)
  double navigator_max_step_m = 1.0;
  int max_stops = 60;

  std::expected<void, core::InputError> Validate() const;
};

// One stop of a drive: the tracker's update, the step taken after it, and the scores.
struct RoverDriveStop {
  FrameRecord record;
  tracker::target::VisualTargetUpdate update;
  core::Vec2 truth_px = core::Vec2(-1, -1);  // the target's true projection (scoring)
  double true_distance_m = 0.0;              // rover to target, horizontal (scoring)
  double estimated_distance_m = 0.0;         // what the decision used
  double target_error_cm = 0.0;              // |estimated - true| target in the rover frame
  core::StepDecision step;
};

struct RoverDriveRun {
  std::string tracker;          // "none" where dead reckoning
  bool dead_reckoning = false;  // no tracker: the goal from the designation alone
  int run = 0;
  std::uint64_t seed = 0;
  core::MissionOutcome outcome = core::MissionOutcome::kCycleLimit;
  std::string failure;  // why it could not start ("" when it did)
  core::Vec2 designated_px = core::Vec2::Zero();
  double designation_range_m = 0.0;
  double designation_error_cm = 0.0;                          // the designation's 3-D error (site frame)
  double final_distance_m = 0.0;                              // true, rover to target
  double final_target_error_cm = 0.0;                         // seed 001 Table I's approach error
  double final_error_px = 0.0, final_error_surface_cm = 0.0;  // 2-D (seed 000's 1 cm criterion)
  bool tracked = false;  // reached the goal, never FAILED, final 2-D within 1 cm on the surface
  double travelled_m = 0.0, odometry_drift_pct = 0.0;  // the pose estimate's (VO's with pose_estimator: vo)
  int vo_steps = 0, vo_converged = 0;                  // visual odometry's steps, those that passed
  std::vector<RoverDriveStop> stops;
  cv::Mat first_left, final_left, subframe_strip;  // engineering data products (run 0)
};

// Seed 001 Table I's columns for one configuration, over the runs that started.
struct RoverDriveRow {
  std::string tracker;
  bool goal = false;            // the configuration the goal judges (goal_tracker)
  bool dead_reckoning = false;  // the row of the runs without a tracker
  int runs = 0, reached_goal = 0, tracked = 0;
  double error_cm_rms = 0.0, error_cm_max = 0.0, error_cm_3sigma = 0.0;  // 3 sigma = 3 x rms
  double stops_mean = 0.0, ms_per_update_mean = 0.0;
};

struct RoverDriveRuns {
  RoverDriveConfig config;
  double render_ms_per_pair = 0.0;
  double designation_error_cm_rms = 0.0, designation_error_cm_3sigma = 0.0;
  core::ApproachErrorBudget budget;  // the seed's model (eqs. 1-5) for these cameras
  double odometry_drift_pct_mean = 0.0;
  int vo_steps = 0, vo_converged = 0;  // over every run
  std::vector<RoverDriveRun> runs;     // every configuration's, then "none"
  std::vector<RoverDriveRow> table;
};

std::expected<RoverDriveRuns, core::Error> RunRoverDrive(const RoverDriveConfig& config);
std::string RoverDriveSummaryJson(const RoverDriveRuns& result);
// summary.json, runs.csv (one row per run), stops.csv (every stop of every run: 2-D, 3-D,
// covariance, scores, scale, roll, state, step), designation.png, final_<tracker>.png
// and subframes_<tracker>.png (run 0), each atomically.
std::expected<void, std::string> WriteRoverDriveOutputs(const RoverDriveRuns& result,
                                                        const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
