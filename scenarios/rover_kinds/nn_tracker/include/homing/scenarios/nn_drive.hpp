#pragma once
// Continuous (frame-rate) driving to a rock with one forward camera (seed 003 chapter 4):
// a small rover with a 320x240 forward camera drives at a steady speed toward a rock; two
// features on the rock's face (left and right of its centre) are designated in the first
// frame with their distance (the seed's premise: known from a stereo map; here simulated
// from the truth, named so); every frame both are tracked (the RBF tracker with one of the
// three extractors, or NCC), the proportional law steers toward their centroid, D* = C /
// (x2 - x1) gives the distance left, and the drive ends when D* reaches the goal, or a
// feature is lost with the `stop` reaction, or the frame limit. Slip takes a fraction of
// each commanded step (sandy slopes), which the wheel encoders do not see and D* does.
// Per frame: hits, dX, dY and its slope, the roll the accelerometer reads (simulated from
// the truth), D*, encoder and vision distances; scored against the true projections.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/option_table.hpp"
#include "homing/core/types.hpp"
#include "homing/models/terrain.hpp"
#include "homing/sim/rover_world.hpp"
#include "homing/tracker/target/rbf_tracker.hpp"

namespace homing::scenarios {

struct ForwardCameraConfig {  // seed 003: a CMOS webcam, 320 x 240, under 30 deg across
  int width_px = 320, height_px = 240;
  double hfov_deg = 28.0;
  // In the rover frame (its origin 0.35 m above the ground): the camera 0.45 m above the
  // ground, tilted so that the features stay in view from the start to the goal.
  double forward_m = 0.25, height_m = 0.10;
  double tilt_deg = 7.0;  // below the horizon
  double read_noise_electrons = 8.0, electrons_per_radiance = 80000.0;
};

// A surface the runs drive on: hard ground, or a sandy slope with slip.
struct NnDriveSurface {
  std::string name = "hard";
  models::TerrainType terrain = models::TerrainType::kFlat;
  double slope_deg = 0.0;
  double slip_mean = 0.0, slip_sigma = 0.01;  // of each commanded step, drawn per frame
  int runs = 5;
};

struct NnDriveConfig {
  std::string name = "nn_tracker";
  std::uint64_t seed = 1;
  sim::RoverWorldParams world;  // the terrain type and slope come from each surface
  int target_rock = 0;
  ForwardCameraConfig camera;
  std::vector<NnDriveSurface> surfaces{{}, {"sandy_slope", models::TerrainType::kShallowIncline, 8.0, 0.25, 0.1, 5}};
  std::vector<std::string> extractors{"HV", "HVMean", "HVMeanGradient", "NCC"};
  std::string goal_extractor = "HVMean";  // the extractor the goal judges: one of `extractors`
  tracker::target::RbfTrackerParams rbf;
  int ncc_template_px = 21;    // NCC: the template (replaced each tracked frame) and
  double ncc_min_score = 0.7;  // the score under which the target is lost (seed 001)
  double frame_rate_hz = 5.0;
  double speed_m_s = 0.15;
  double k1 = 2.0;                          // the steering gain (seed 003 k1)
  double max_steering_deg = 30.0;           // the steering angle limit (a bicycle model of the wheelbase)
  double start_distance_m = 6.0;            // camera to the features' centroid, horizontal
  double start_bearing_deg = 6.0;           // each run starts with the rock up to this off its heading
  double goal_distance_m = 1.2;             // the drive ends when D* reaches it
  double goal_tolerance_m = 0.3;            // reached: the true distance within this of the goal
  double feature_half_separation_m = 0.12;  // the two features: this left and right of the rock's centre
  double heading_sigma_deg = 0.05;          // per frame, the steering's execution error
  int max_frames = 400;
  int max_lost_frames = 25;  // lost this many frames in a row: the drive ends (enlarge_search)
  double wrong_px = 5.0;     // scoring: a tracked feature this far from its true projection is wrong
  static constexpr double kMinWrongPx = 0.1, kMaxWrongPx = 1000.0;

  // The first field out of its range or inconsistent, as a field error (its path from
  // the scenario's root: "drive.speed_m_s", "rbf", "surfaces").
  std::expected<void, core::InputError> Validate() const;
};

// The drive's fields (`drive:` in scenario files), each with its range, declared once: the
// reader checks them as it reads, Validate checks a configuration built in code.
const core::OptionTable<NnDriveConfig>& NnDriveFields();

struct NnDriveFrame {
  int frame = 0;
  core::Vec2 p1_px = core::Vec2::Zero(), p2_px = core::Vec2::Zero();  // tracked
  int hits1 = 0, hits2 = 0;                                           // RBF: the network's response; NCC: score x 100
  bool lost = false;                                                  // either feature not found
  double dx_px = 0.0, dy_px = 0.0, dy_slope_px = 0.0, roll_residual_px = 0.0;
  double roll_deg = 0.0;  // the accelerometer's (simulated from the truth)
  double d_star_m = 0.0;  // 0 when not computed (lost)
  double steering_rad = 0.0;
  double wheel_distance_m = 0.0, vision_distance_m = 0.0;  // since the start
  // Scoring (truth):
  double true_distance_m = 0.0, true_travelled_m = 0.0;
  double error1_px = 0.0, error2_px = 0.0;  // tracked against the true projections
  int neurons = 0;
};

struct NnDriveRun {
  std::string extractor, surface;
  bool goal = false;  // a run of the extractor the goal judges (goal_extractor)
  int run = 0;
  std::uint64_t seed = 0;
  std::vector<NnDriveFrame> frames;
  int lost_frames = 0, neurons = 0;
  bool reached_target = false;
  std::string end_reason;
  double final_true_distance_m = 0.0, final_d_star_m = 0.0;
  double slip_pct_mean = 0.0;
  double ms_per_update_mean = 0.0;  // both features' tracker updates, per frame
};

struct NnDriveRuns {
  NnDriveConfig config;
  std::vector<NnDriveRun> runs;  // extractor-major, then surface, then run
};

std::expected<NnDriveRuns, core::Error> RunNnDrive(const NnDriveConfig& config);

// The frames one run saw, so that other trackers replay exactly them (`homing bench rbf`).
struct NnDriveRecording {
  NnDriveRun run;
  std::vector<cv::Mat> frames;                                    // CV_8U; frame 0 the designation's
  core::Vec2 px1 = core::Vec2::Zero(), px2 = core::Vec2::Zero();  // the designated features
  std::vector<core::Vec2> true1_px, true2_px;                     // per frame, scoring only (NaN: not in view)
  double designated_distance_m = 0.0, k2 = 0.0;                   // D* = C / (x2 - x1), C = D0 k2 (x2 - x1)_0 / k2
};
std::expected<NnDriveRecording, core::Error> RecordNnDrive(const NnDriveConfig& config, std::size_t surface_index,
                                                           int run, const std::string& extractor);

std::string NnDriveSummaryJson(const NnDriveRuns& result);
// summary.json, runs.csv, frames.csv (every frame of every run: the plots' data).
std::expected<void, std::string> WriteNnDriveOutputs(const NnDriveRuns& result, const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
