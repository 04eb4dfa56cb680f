#pragma once
// Rover targeted driving on rendered images (seed 001 section 5). A `kind: rover` run
// collects one data set: the rover drives (straight at a large rock from
// start_distance_m to end_distance_m in steps of step_fraction of the remaining
// distance, 5.1; crab around it at start_distance_m over arc_deg in steps of step_deg,
// facing it, 5.2; or turns in place beside it over arc_deg, 5.3), stopping to take a
// navcam stereo pair with the mast pointed at the rock; then every tracker
// configuration, and every peer, tracks every target (points on the rock in two lines)
// through the same images, a skip N giving the larger step 1 - (1 - f)^(N + 1) straight
// or (N + 1) step_deg crab and turn. A target counts as tracked if it never reached
// FAILED and its final 2-D estimate lies within 1 cm, on the target surface, of the
// true projection (seed 000 section 3).
#include <cstdint>
#include <expected>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/scenarios/rover_cameras.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/sim/rover_world.hpp"
#include "homing/tracker/target/visual_target_tracker.hpp"
#include "homing/tracker/vo/visual_odometry.hpp"

namespace homing::scenarios {

// A tracker configuration of the run's table.
struct RoverTrackerConfig {
  std::string name;  // e.g. "ncc", "ncc_scale", "flown"
  tracker::target::VisualTargetTrackerParams params;
};

enum class RoverMotion { kStraight, kCrab, kTurnInPlace };
std::string_view ToString(RoverMotion motion);

// A peer on the same images: OpenCV contrib's "csrt" or "kcf", or a type registered from
// outside the pipeline (the app registers ViSP's "visp_zncc" template tracker when built
// with ViSP); a box of box_px centred on the designated pixel, the library's defaults or a
// setting tuned for grey natural texture.
struct RoverPeerConfig {
  std::string name;
  std::string type = "csrt";
  int box_px = 21;
  bool tuned = false;
};

// A registered peer type: started on the first left image (8-bit grey) at the designated
// pixel, it gives a step that tracks the next image (8-bit grey) to the new pixel, or
// says why it lost the target.
using RoverPeerStep = std::function<std::expected<core::Vec2, std::string>(const cv::Mat& grey8)>;
using RoverPeerFactory = std::function<std::expected<RoverPeerStep, std::string>(
    const RoverPeerConfig& config, const cv::Mat& first_grey8, const core::Vec2& designated_px)>;
// Registers (or replaces) a peer type; call before reading scenario files.
void RegisterRoverPeerType(const std::string& type, RoverPeerFactory factory);
// Every peer type a rover run can compare ("csrt", "kcf" and the registered ones), and whether
// `type` is one of them.
std::vector<std::string> RoverPeerTypes();
bool IsRoverPeerType(const std::string& type);

// A fault injected into the data set at stops [first_stop, last_stop] (seed 000's fault
// table, seed 001 5.5): a lost left or right image (a black frame), an occluder passing
// in front of the rock (an image-space disc of other texture over the rock's true
// image, 1.2 times its radius: fault injection, placed from the truth), or a cloud over
// the sun (its irradiance scaled by sun_fraction: shadows fade, the face darkens).
struct RoverFault {
  enum class Kind { kLeftDropout, kRightDropout, kOcclusion, kCloud } kind = Kind::kOcclusion;
  int first_stop = 1, last_stop = 1;
  double sun_fraction = 0.15;
};
std::string_view ToString(RoverFault::Kind kind);

struct RoverConfig {
  std::string name = "straight";
  std::uint64_t seed = 1;
  sim::RoverWorldParams world;
  int target_rock = 0;  // the rock the targets are on
  NavcamConfig navcam;
  RoverMotion motion = RoverMotion::kStraight;
  double start_distance_m = 10.0;  // rover to rock centre (crab: the circle's radius)
  double end_distance_m = 2.3;     // straight
  double step_fraction = 0.05;     // straight
  double arc_deg = 70.0;           // crab and turn in place: the total heading change
  double step_deg = 5.0;           // crab and turn in place: one step
  std::vector<int> skips{0, 1, 2, 3, 4};
  int targets = 20;          // in two lines on the rock
  int boundary_targets = 0;  // more, on the rock's occluding boundary
  // How the targets are designated (seed 001 section 3): a pixel in the first left image,
  // or a 3-D site-frame point known to designation_sigma_m (drawn around the truth: a
  // point from an earlier stereo map), projected there by the tracker.
  enum class Designation { kPixel, kSitePoint } designation = Designation::kPixel;
  double designation_sigma_m = 0.02;
  double slip_mean = 0.0;          // along the motion (a slope's mean slip)
  double slip_sigma = 0.01;        // 1 sigma
  double heading_sigma_deg = 0.2;  // per step, the gyro's error
  // The rover's pose estimate between stops (seed 000 "Estimate Pose"; seed 001 5.5):
  // wheels alone (heading from the wheels too, the body taken level), wheels with the IMU
  // (pitch and roll from gravity), or stereo visual odometry on the navcam pairs seeded
  // by wheels and IMU, falling back to them for a step it fails.
  enum class PoseEstimator { kWheels, kWheelsImu, kVisualOdometry } pose_estimator = PoseEstimator::kWheelsImu;
  tracker::vo::VoParams vo;
  // The pair VO runs on: the navcams (pointed at the target by the mast) or the hazcams
  // (fixed on the body, rendered at each stop for VO only).
  enum class VoCameras { kNavcams, kHazcams } vo_cameras = VoCameras::kNavcams;
  HazcamConfig hazcam;
  double vo_step_m = 0.0;  // hazcams: a VO pair at least every this far between stops (0: only at stops)
  std::vector<RoverTrackerConfig> trackers;  // empty: DefaultRoverTrackers()
  // The configuration the kind's goal judges (one of `trackers`, checked when read).
  std::string goal_tracker = "flown";
  std::vector<RoverPeerConfig> peers;
  std::vector<RoverFault> faults;

  std::expected<void, core::InputError> Validate() const;
};
std::string_view ToString(RoverConfig::PoseEstimator estimator);
std::string_view ToString(RoverConfig::VoCameras cameras);

// The seed's comparison: pure NCC, NCC with template scale, and the flown tracker.
std::vector<RoverTrackerConfig> DefaultRoverTrackers();
// Of those, the flown configuration (NCC with template scale and roll).
RoverTrackerConfig FlownTracker();

struct RoverTargetRun {
  std::string tracker;
  bool peer = false;
  int skip = 0;
  int target = 0;
  bool boundary = false;  // picked on the occluding boundary
  double step_pct = 0.0, step_deg = 0.0;
  core::Vec2 designated_px = core::Vec2::Zero();
  bool tracked = false;                               // the seed 000 criterion
  bool failed = false;                                // reached FAILED (or the designation failed)
  std::string designation_error;                      // why the designation failed ("" when it did not)
  double final_error_px = 0.0, final_error_cm = 0.0;  // 2-D error, and on the surface
  double final_3d_error_cm = 0.0;
  std::vector<FrameRecord> frames;
  std::vector<tracker::target::VisualTargetUpdate> updates;
  std::vector<core::Vec2> truth_px;  // the target's true projection at each update (scoring only)
};

struct RoverTableRow {
  std::string tracker;
  bool peer = false;
  bool goal = false;  // the configuration the goal judges (goal_tracker)
  double step_pct = 0.0, step_deg = 0.0;
  int targets = 0, tracked = 0;
  int boundary_targets = 0, boundary_tracked = 0;              // of those, on the occluding boundary
  double final_error_cm_mean = 0.0, final_error_cm_max = 0.0;  // over tracked targets
  double ms_per_update_mean = 0.0;
  // Updates NORMAL while the tracked pixel is more than kFalseMatchPx from the target's true
  // projection (scoring only): a confident false match.
  int normal_while_off = 0;
};
inline constexpr double kFalseMatchPx = 5.0;

struct RoverRun {
  RoverConfig config;
  int stops = 0;
  double render_ms_per_pair = 0.0;
  // The traverse's truth against its odometry: slip per step (1 - true / commanded
  // distance, in %) and the pose estimate's final position error over the distance
  // travelled; with visual odometry, its steps and those it failed (fell back to wheels).
  double slip_pct_mean = 0.0, slip_pct_max = 0.0;
  double travelled_m = 0.0, odometry_drift_pct = 0.0;  // the pose estimate's (VO's when it ran)
  double wheel_drift_pct = 0.0;                        // the wheels-and-IMU twin's on the same draws
  int vo_steps = 0, vo_converged = 0;
  std::vector<std::string> vo_failures;  // per failed step: "stop k: reason"
  double vo_ms_mean = 0.0;
  // Per stop: the exposure it was taken with and the target subframe's mean level (of
  // full scale) it gave (seed 001 4.5).
  std::vector<double> exposure_electrons_per_radiance, subframe_fraction;
  std::vector<RoverTargetRun> runs;
  std::vector<RoverTableRow> table;
  double ms_per_update_mean = 0.0, ms_per_update_std = 0.0;  // homing's configurations
  // Engineering data products (seed 000 section 5.6): the data set's first and last left
  // images (grey CV_32F) and a strip of the 161x161 subframes around target 0 as the
  // last tracker configuration followed it without skips (seed 001 Fig. 15/17).
  cv::Mat first_left, final_left, subframe_strip;
};

std::expected<RoverRun, core::Error> RunRover(const RoverConfig& config);
std::string RoverSummaryJson(const RoverRun& run);
// summary.json, targets.csv (one row per target run), frames.csv (every update of every
// run: the common frame columns plus the tracker's own), designation.png (the first
// image, a cross at each designated target), final_<tracker>.png (the last image, a
// cross at each target's final estimate without skips: green tracked, red not) and
// subframes.png, each atomically.
std::expected<void, std::string> WriteRoverOutputs(const RoverRun& run, const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
