#pragma once
// Open-loop rendezvous scenarios with ground truth (seed 004 IV.B-C): a scripted camera
// trajectory around the rendered mock-up (first translation along the optical axis toward
// the mock-up centre, fly-around to the docking-port axis, final translation), tracked
// frame by frame by the edge tracker; every frame's estimate is compared with the exact
// pose. Errors are seed 004's measure: position error in the camera frame as a
// percentage of the camera-target distance, rotation error per axis in degrees.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/core/se3.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/scenarios/imperfect_camera.hpp"
#include "homing/scenarios/start_monte_carlo.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/sim/lighting.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/edge_params.hpp"

namespace homing::scenarios {

struct OpenLoopConfig {
  std::string name = "nominal";
  std::uint64_t seed = 1;
  double rate_hz = 15.0;
  double speed_m_s = 0.015;            // seed 004: 0.015 m/s (0.40 m/s in space)
  double start_distance_m = 1.56;      // first translation from here ...
  double flyaround_distance_m = 0.62;  // ... to here, then the fly-around at this distance
  double final_distance_m = 0.135;     // final translation along the docking axis to here
  double approach_angle_deg = 35.0;    // angle of the first translation from the docking axis
  std::string configuration = "C2";    // C1 or C2 (seed 004 Table I)
  TargetSpec target;                   // the mock-up (wing_angle_deg 90: wings edge-on, seed 004 IV.C.2) or a mesh
  int supersampling = 2;
  double read_noise_electrons = 8.0;
  bool shot_noise = true;
  double mli_roughness = 0.3;                  // crinkled insulating film on the bus (0: a smooth film)
  int max_frames = 0;                          // 0: the whole trajectory
  sim::LightingSchedule lighting;              // empty: the nominal sun
  bool switch_models_on_light_change = false;  // seed 004 IV.C.3's multi-model solution
  core::InitialPoseError initial_error;        // of the first pose given to the tracker
  // > 0: after the run, its frames are tracked again from this many starts drawn with
  // initial_error (draw 0 is the run's own start); the run then needs max_frames.
  int monte_carlo_starts = 0;
  int converge_within_frames = 15;
  // Set (with monte_carlo_starts): each start is instead a coarse prior, acquired from.
  std::optional<core::CoarsePrior> coarse_prior;
  bool constant_velocity = false;  // the tracker's large-motion options (off: seed 004)
  int pyramid_levels = 0;
  // The modalities of the built-in target's bands (registry names), and each modality's
  // fields by name (`tracker.<name>`), for every band.
  std::vector<std::string> modalities{"edge"};
  std::map<std::string, core::OptionValues, std::less<>> modality_options;
  std::filesystem::path camera_file;  // any camera file (pinhole, CAHVOR, ...); empty: the lab pinhole
  ImperfectCamera imperfect_camera;   // lens distortion, blur, the tracker's calibration error

  std::expected<void, std::string> Validate() const;
};

// An illumination event the tracker side detected from the image.
struct LightEvent {
  int frame = 0;
  std::string level;  // "low" or "good"
};

struct OpenLoopRun {
  OpenLoopConfig config;
  std::vector<FrameRecord> frames;
  int model_switches = 0;
  std::optional<StartMonteCarlo> monte_carlo;
  std::vector<LightEvent> light_events;  // summary illumination_events
};

// The scripted camera pose (cMo) at time t, with its phase name; nullopt after the end.
struct TrajectoryPoint {
  core::SE3 cMo;
  std::string phase;
};
std::optional<TrajectoryPoint> OpenLoopTrajectory(const OpenLoopConfig& config, double t_s);

// What an open-loop scenario renders: the target's scene (the mock-up or a mesh file), the lab camera, the renderer,
// the lighting schedule and the sensor, frame by frame. The runner and the edge
// benchmark (`homing bench edge`) render the same frames through it.
class OpenLoopWorld {
 public:
  static std::expected<OpenLoopWorld, core::Error> Create(const OpenLoopConfig& config);
  // Frame k at the trajectory's pose cMo (image: 8-bit grey); the lighting index used.
  int Render(int k, const core::SE3& cMo, sim::RenderOutput& out) const;

  const OpenLoopConfig& config() const { return config_; }
  const Target& target() const { return *target_; }
  const models::RayScene& scene() const { return *scene_; }
  const core::Camera& camera() const { return camera_; }                  // the one that renders
  const core::Camera& tracker_camera() const { return tracker_camera_; }  // the one the tracker is told
  const sim::LightingSchedule& lighting() const { return schedule_; }

 private:
  OpenLoopWorld() = default;
  OpenLoopConfig config_;
  std::shared_ptr<const Target> target_;
  std::shared_ptr<const models::RayScene> scene_;
  core::Camera camera_, tracker_camera_;
  std::shared_ptr<const sim::Renderer> renderer_;
  sim::LightingSchedule schedule_;
};

// video_path (optional): an overlay MP4 of the tracked model and its sites on every frame.
std::expected<OpenLoopRun, core::Error> RunOpenLoop(const OpenLoopConfig& config,
                                                    const std::filesystem::path& video_path = {});
std::string OpenLoopSummaryJson(const OpenLoopRun& run);
// summary.json and frames.csv (and starts.csv for a Monte Carlo run), atomically.
std::expected<void, std::string> WriteOpenLoopOutputs(const OpenLoopRun& run, const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
