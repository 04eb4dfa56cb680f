#pragma once
// Seed 004 IV.C.1, Table II: the largest inter-frame lateral motion of the target in the
// image (px/frame, along the camera's x or y, orientation aligned with the mock-up's
// docking axis) that the edge tracker still follows, per configuration and distance.
// One trial: the camera at rest for the initial frame, then translating at a constant
// speed so the target crosses `travel_px` of the image; it is followed if every frame
// is tracked and within 1 % of the distance and 5 deg of the truth (seed 004's bound on
// its own rotation errors: a pose within it is followed, not lost). The limit is found
// by doubling the speed until a trial fails, then bisecting to `resolution_px`.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/scenarios/tracker_health_options.hpp"

namespace homing::scenarios {

struct TranslationSweepConfig {
  std::string name = "translation_sweep";
  std::uint64_t seed = 1;
  std::vector<std::string> configurations{"C1", "C2"};
  std::vector<double> distances_m{0.3, 0.5, 0.9, 1.3};
  std::vector<std::string> axes{"x", "y"};
  TargetSpec target;  // the mock-up or a mesh with its .cao bands (then C1 and C2 both use them)
  double rate_hz = 15.0;
  core::InitialPoseError initial_error;  // the tracker's first pose, off the truth
  double travel_px = 160.0;              // image distance the target covers in one trial
  double max_speed_px = 96.0;            // the search stops here
  double resolution_px = 0.25;
  // The tracker's large-motion options (seed 004 had neither).
  bool constant_velocity = true;
  int pyramid_levels = 2;
  TrackerHealthOptions health;  // tracker.health, max_lost_updates, reacquire
  int supersampling = 2;
  double read_noise_electrons = 8.0;
  bool shot_noise = true;

  std::expected<void, core::InputError> Validate() const;
};

struct SweepTrial {
  std::string configuration, axis;
  double distance_m = 0.0, speed_px = 0.0;
  int frames = 0;
  bool followed = false;
  int first_failure = -1;  // frame index, -1 if followed
  double max_err_pct = 0.0, max_err_deg = 0.0;
};

struct SweepLimit {
  std::string configuration, axis;
  double distance_m = 0.0;
  double limit_px = 0.0;       // largest followed speed (0 if none)
  double seed_px = 0.0;        // seed 004 Table II (0 where the seed has no value)
  double real_cm_frame = 0.0;  // the limit as chaser motion in space (cm/frame)
};

struct TranslationSweepRun {
  TranslationSweepConfig config;
  std::vector<SweepTrial> trials;
  std::vector<SweepLimit> limits;
};

// Seed 004 Table II's limit (px/frame), or 0 for a distance/axis the table lacks.
double SeedTableIiLimit(const std::string& configuration, double distance_m, const std::string& axis);

std::expected<TranslationSweepRun, core::Error> RunTranslationSweep(const TranslationSweepConfig& config);
std::string TranslationSweepSummaryJson(const TranslationSweepRun& run);
// summary.json and trials.csv, atomically.
std::expected<void, std::string> WriteTranslationSweepOutputs(const TranslationSweepRun& run,
                                                              const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
