#pragma once
// Monte Carlo over an imperfect start: the same rendered frames tracked again
// from many starting poses (or acquired from many coarse priors), each off the truth by the initial error's exact
// translation and rotation in its own random directions (core::PerturbPose, draw = start index), and scored against the
// truth: a start has converged once every frame from then on is tracked within the nominal accuracy (seed 004's C2
// targets).
#include <expected>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "homing/core/camera.hpp"
#include "homing/core/error.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/tracker/edge/acquisition.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::scenarios {

// Seed 004's C2 accuracy (x, y < 0.04 %, z < 0.25 % of the distance, each rotation
// axis < 1 deg), the nominal approach's measured accuracy and the bar a start must reach.
inline constexpr double kNominalLateralPct = 0.04;
inline constexpr double kNominalRangePct = 0.25;
inline constexpr double kNominalRotationDeg = 1.0;
bool WithinNominalAccuracy(const FrameRecord& f);

struct StartMonteCarloConfig {
  core::InitialPoseError error;
  // Set: each start is a coarse prior drawn from the truth (core::DrawCoarsePrior) handed to
  // the tracker's acquisition (tracker/edge/acquisition.hpp) instead of an Initialize.
  std::optional<core::CoarsePrior> coarse_prior;
  tracker::edge::AcquisitionParams acquisition;
  int starts = 100;                 // draws 0 .. starts-1
  int converge_within_frames = 15;  // a start converges when frame k and all after are within accuracy, k < this
};

struct StartOutcome {
  int draw = 0;
  int frames_to_converge = -1;  // the first frame from which every frame is within accuracy; -1: none
  bool converged = false;       // 0 <= frames_to_converge < converge_within_frames
  double first_frame_ms = 0.0;  // the first Track(), the search from the prior
  double acquire_ms = 0.0;      // the acquisition from a coarse prior (hypotheses and refinement)
  bool self_acquired = false;   // what the acquisition itself reported (its fit to the image)
  int hypotheses = 0;
  FrameRecord last;  // the last frame, for its errors
};

struct StartMonteCarlo {
  StartMonteCarloConfig config;
  int frames = 0;
  std::vector<StartOutcome> starts;
};

// Tracks `frames` (with their truth) once per start, in parallel; each start gets its own
// tracker built from `tracker_config`, the camera and the visibility scene.
std::expected<StartMonteCarlo, core::Error> RunStartMonteCarlo(const StartMonteCarloConfig& config,
                                                               const std::vector<AcquiredFrame>& frames,
                                                               const tracker::ModelTrackerConfig& tracker_config,
                                                               const core::Camera& camera,
                                                               const models::RayScene* scene);

// summary.json's "initial_error_monte_carlo" and the per-start table starts.csv.
nlohmann::json StartMonteCarloJson(const StartMonteCarlo& mc);
std::string StartsCsv(const StartMonteCarlo& mc);

}  // namespace homing::scenarios
