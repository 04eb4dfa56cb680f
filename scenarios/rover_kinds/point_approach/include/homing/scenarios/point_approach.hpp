#pragma once
// The rover point-target approach on homing's core alone: a target designated by
// stereo at ~10 m, a stop-and-track drive to 2 m with a pointed mast stereo pair
// (CAHVOR models), wheel odometry that does not see slip, and point-stereo updates
// with the distance-tolerance loss criterion (seed 001 sections 4.2, 4.6, 5.4). It
// measures what seed 001 Table I predicts: the approach error with and without
// visual tracking, over a Monte-Carlo result.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/core/stop_and_track.hpp"
#include "homing/scenarios/tracking_loop.hpp"

namespace homing::scenarios {

struct PointApproachConfig {
  std::string name = "point_approach";
  std::uint64_t seed = 1;
  int monte_carlo_runs = 40;
  // Stereo pair on the mast (seed 001 navcam: f = 6 mm, 4.65 um pixels, B = 20 cm).
  int width_px = 1024;
  int height_px = 768;
  double focal_length_m = 0.006;
  double pixel_size_m = 4.65e-6;
  double radial_k1 = -0.02;  // the lens's radial distortion (CAHVOR r1)
  double baseline_m = 0.20;
  double mast_height_m = 1.5;
  double pixel_noise_px = 0.2;  // per coordinate, 1 sigma
  // Target.
  double target_range_m = 10.0;
  double target_bearing_deg = 10.0;
  double target_height_m = 0.1;
  // Approach (seed 001 section 5.4 and seed 000 section 5.1).
  double goal_distance_m = 2.0;
  double goal_tolerance_m = 0.01;
  double step_fraction = 0.10;
  double navigator_max_step_m = 1.0;
  double pose_estimator_max_step_m = 5.0;
  // Odometry: the fraction of each commanded step lost to slip, and heading noise.
  double slip_mean = 0.05;
  double slip_sigma = 0.02;
  double heading_sigma_deg = 0.3;
  // Tracker fault protection (seed 001 section 4.6).
  int max_lost_updates = 2;
  double distance_tolerance_sigma = 3.0;

  std::expected<void, core::InputError> Validate() const;
  double FocalPx() const { return focal_length_m / pixel_size_m; }
};

// One stop: the loop's record (target in the rover frame, truth, state) and what this
// kind adds.
struct PointApproachCycle {
  FrameRecord record;
  double true_distance_m = 0.0;
  double target_error_m = 0.0;  // |estimated - true| target position in the rover frame
  core::StepDecision step;      // zero on the last stop
};

struct PointApproachRun {
  std::uint64_t seed = 0;
  bool tracking = true;
  core::MissionOutcome outcome = core::MissionOutcome::kCycleLimit;
  int stops = 0;
  double final_distance_m = 0.0;      // true horizontal distance at the end
  double final_target_error_m = 0.0;  // target position error at the end (seed 001's approach error)
  double designation_error_m = 0.0;   // target position error at designation
  std::vector<PointApproachCycle> cycles;
};

PointApproachRun RunPointApproach(const PointApproachConfig& config, std::uint64_t seed, bool tracking);

struct PointApproachRuns {
  PointApproachConfig config;
  std::vector<PointApproachRun> tracked;
  std::vector<PointApproachRun> untracked;
};
PointApproachRuns RunPointApproachRuns(const PointApproachConfig& config);

// summary.json, runs.csv and frames.csv (every stop of the first tracked run: the common
// frame columns plus true_distance_m, target_error_m, step_m, step_limited_by) in out_dir, each atomically.
std::expected<void, std::string> WritePointApproachOutputs(const PointApproachRuns& result,
                                                           const std::filesystem::path& out_dir);
// The summary as JSON text (also printed by the CLI).
std::string PointApproachSummaryJson(const PointApproachRuns& result);

}  // namespace homing::scenarios
