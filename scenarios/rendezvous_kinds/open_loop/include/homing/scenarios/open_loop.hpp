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
#include "homing/core/input_error.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/core/se3.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/scenarios/rendezvous_world.hpp"
#include "homing/scenarios/start_monte_carlo.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/scenarios/tracker_health_options.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/sim/lighting.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/edge_params.hpp"

namespace homing::scenarios {

// The world and the path are the fixture's (rendezvous_world.hpp), with its defaults.
struct OpenLoopConfig : RendezvousWorldSpec, ApproachPath {
  std::string name = "nominal";
  std::string configuration = "C2";            // C1 or C2 (seed 004 Table I)
  int max_frames = 0;                          // 0: the whole trajectory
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
  TrackerHealthOptions health;  // tracker.health, max_lost_updates, reacquire

  std::expected<void, core::InputError> Validate() const;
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

// The world an open-loop run renders (the config checked, the path outside the target):
// the runner and the translation sweep render the same frames through it.
std::expected<RendezvousWorld, core::Error> MakeOpenLoopWorld(const OpenLoopConfig& config);

// video_path (optional): an overlay MP4 of the tracked model and its sites on every frame.
std::expected<OpenLoopRun, core::Error> RunOpenLoop(const OpenLoopConfig& config,
                                                    const std::filesystem::path& video_path = {});
std::string OpenLoopSummaryJson(const OpenLoopRun& run);
// summary.json and frames.csv (and starts.csv for a Monte Carlo run), atomically.
std::expected<void, std::string> WriteOpenLoopOutputs(const OpenLoopRun& run, const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
