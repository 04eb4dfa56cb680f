#pragma once
// Closed-loop rendezvous (seed 004 III and IV.E): the rendered mock-up seen by a camera on a
// Viper 850 arm on a rail; every frame: render (arm joints -> camera pose) -> track (the
// edge tracker, C2 with model switching) -> 2 1/2 D servo (or PBVS / IBVS) toward the
// phase's desired pose -> camera twist capped to the approach speeds -> joint velocities
// (damped least squares) -> integrate at the frame rate. Phases: first translation (the
// target centred, closing to the fly-around distance on the approach line), fly-around
// (to the docking-port axis), final translation (to the docking distance). A phase ends
// when the tracked pose is within its tolerance of the phase's goal.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/imperfect_camera.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/scenarios/tracker_health_options.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/sim/lighting.hpp"

namespace homing::scenarios {

struct ClosedLoopConfig {
  std::string name = "strong_light";
  std::uint64_t seed = 1;
  std::string law = "2.5d";              // 2.5d | pbvs | ibvs
  double lambda = 0.6;                   // servo gain (1/s)
  core::InitialPoseError initial_error;  // the tracker's first pose, off the truth
  TargetSpec target;                     // the mock-up or a mesh with its .cao bands
  double rate_hz = 15.0;
  double start_distance_m = 1.2;
  double approach_angle_deg = 20.0;
  double start_offset_deg = 2.0;  // the target off the image centre at the start
  double flyaround_distance_m = 0.62;
  double final_distance_m = 0.135;
  // Approach speeds: seed 004's forced translation, 0.05-0.10 m/s in space, mapped to the
  // lab by the seed's own ratio (0.015 m/s in the lab = 0.40 m/s in space).
  double max_speed_space_m_s = 0.10;
  double max_rotation_deg_s = 3.0;
  double waypoint_tolerance_m = 0.004, waypoint_tolerance_deg = 1.0;  // end of phases 1 and 2
  double dock_tolerance_m = 0.0003, dock_tolerance_deg = 0.15;        // end of the final phase
  double max_time_s = 600.0;
  // The lab (world frame f: the rail along +z, y up): the rail's length and where the
  // mock-up's centre stands; its docking axis points back along the rail.
  double rail_length_m = 1.6;
  core::Vec3 mockup_position_m{0.2, 0.74, 1.83};
  int supersampling = 1;
  double read_noise_electrons = 8.0;
  ImperfectCamera imperfect_camera;  // lens distortion, blur, the tracker's calibration error
  bool shot_noise = true;
  sim::LightingSchedule lighting;  // empty: strong sun
  TrackerHealthOptions health;     // tracker.health, max_lost_updates, reacquire

  std::expected<void, core::InputError> Validate() const;
  double max_speed_lab_m_s() const { return max_speed_space_m_s * 0.015 / 0.40; }
};

// One frame: the one recorder's FrameRecord (truth, estimate, errors, tracker state),
// then what the closed loop adds.
struct ClosedLoopFrame {
  FrameRecord record;
  bool in_view = true;
  double servo_error = 0.0;               // |s - s*|
  double err_t_m = 0.0, err_r_deg = 0.0;  // true pose to the phase goal
  core::Twist v = core::Twist::Zero();
  Eigen::VectorXd q;
  double image_x_px = 0.0, image_y_px = 0.0;  // the target centre's projection
  double loop_ms = 0.0;                       // render, track, servo and arm
};

struct ClosedLoopPhase {
  std::string name;
  int frames = 0;
  double end_error_m = 0.0, end_error_deg = 0.0;
};

struct ClosedLoopRun {
  ClosedLoopConfig config;
  std::vector<ClosedLoopFrame> frames;
  std::vector<ClosedLoopPhase> phases;
  bool converged = false;
  double final_t_m = 0.0, final_r_deg = 0.0;
  int joint_limit_violations = 0;
  // The chain's joint limits (rail in m, arm joints in rad) and the smallest distance any
  // joint came to one of them, as a fraction of that joint's range (0.5: never left the middle).
  std::vector<std::pair<double, double>> joint_limits;
  double min_joint_margin = 0.5;
  bool target_always_in_view = true;
  double path_length_m = 0.0, max_image_excursion_px = 0.0;
};

// video_dir (optional): writes overlay.mp4 (the chaser camera with the tracked model) and
// lab.mp4 (a third-person view of the arm, its rail and the mock-up), every 5th frame of
// the run at 15 frames/s (a 5x time-lapse).
std::expected<ClosedLoopRun, core::Error> RunClosedLoop(const ClosedLoopConfig& config,
                                                        const std::filesystem::path& video_dir = {});
std::string ClosedLoopSummaryJson(const ClosedLoopRun& run);
std::expected<void, std::string> WriteClosedLoopOutputs(const ClosedLoopRun& run, const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
