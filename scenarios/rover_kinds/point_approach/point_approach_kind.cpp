#include <fmt/format.h>
#include "homing/scenarios/point_approach.hpp"

#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/kind_run.hpp"
#include "homing/scenarios/scenario_fields.hpp"

namespace homing::scenarios::kinds {
namespace {

// camera: {width_px, height_px, focal_length_m, pixel_size_m, radial_k1, baseline_m, mast_height_m,
// pixel_noise_px}: the simulated mast pair.
std::expected<void, core::InputError> ReadCamera(const YamlFields& root, PointApproachConfig& c) {
  auto camera = root.Child("camera");
  if (!camera) return std::unexpected(camera.error());
  HOMING_TRY(camera->AllowOnly({"width_px", "height_px", "focal_length_m", "pixel_size_m", "radial_k1", "baseline_m",
                                "mast_height_m", "pixel_noise_px"}));
  HOMING_TRY(camera->Read("width_px", c.width_px));
  HOMING_TRY(camera->Read("height_px", c.height_px));
  HOMING_TRY(camera->Read("focal_length_m", c.focal_length_m));
  HOMING_TRY(camera->Read("pixel_size_m", c.pixel_size_m));
  HOMING_TRY(camera->Read("radial_k1", c.radial_k1));
  HOMING_TRY(camera->Read("baseline_m", c.baseline_m));
  HOMING_TRY(camera->Read("mast_height_m", c.mast_height_m));
  HOMING_TRY(camera->Read("pixel_noise_px", c.pixel_noise_px));
  return {};
}

std::expected<PointApproachConfig, core::InputError> ParsePointApproach(const YamlFields& root) {
  PointApproachConfig c;
  HOMING_TRY(root.AllowOnly(
      {"kind", "name", "seed", "monte_carlo_runs", "camera", "target", "approach", "odometry", "tracker"}));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(root.Read("monte_carlo_runs", c.monte_carlo_runs));

  HOMING_TRY(ReadCamera(root, c));

  auto target = root.Child("target");
  if (!target) return std::unexpected(target.error());
  HOMING_TRY(target->AllowOnly({"range_m", "bearing_deg", "height_m"}));
  HOMING_TRY(target->Read("range_m", c.target_range_m));
  HOMING_TRY(target->Read("bearing_deg", c.target_bearing_deg));
  HOMING_TRY(target->Read("height_m", c.target_height_m));

  auto approach = root.Child("approach");
  if (!approach) return std::unexpected(approach.error());
  HOMING_TRY(approach->AllowOnly(
      {"goal_distance_m", "tolerance_m", "step_fraction", "navigator_max_step_m", "pose_estimator_max_step_m"}));
  HOMING_TRY(approach->Read("goal_distance_m", c.goal_distance_m));
  HOMING_TRY(approach->Read("tolerance_m", c.goal_tolerance_m));
  HOMING_TRY(approach->Read("step_fraction", c.step_fraction));
  HOMING_TRY(approach->Read("navigator_max_step_m", c.navigator_max_step_m));
  HOMING_TRY(approach->Read("pose_estimator_max_step_m", c.pose_estimator_max_step_m));

  auto odometry = root.Child("odometry");
  if (!odometry) return std::unexpected(odometry.error());
  HOMING_TRY(odometry->AllowOnly({"slip_mean", "slip_sigma", "heading_sigma_deg"}));
  HOMING_TRY(odometry->Read("slip_mean", c.slip_mean));
  HOMING_TRY(odometry->Read("slip_sigma", c.slip_sigma));
  HOMING_TRY(odometry->Read("heading_sigma_deg", c.heading_sigma_deg));

  auto tracker = root.Child("tracker");
  if (!tracker) return std::unexpected(tracker.error());
  HOMING_TRY(tracker->AllowOnly({"max_lost_updates", "distance_tolerance_sigma"}));
  HOMING_TRY(tracker->Read("max_lost_updates", c.max_lost_updates));
  HOMING_TRY(tracker->Read("distance_tolerance_sigma", c.distance_tolerance_sigma));

  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

}  // namespace

Kind PointApproachKind() {
  Kind k{"point_approach", "a rover's point approach with point stereo, Monte Carlo", "", {}, {}, {}, {}};
  k.parse = [](const YamlFields& root) { return AsScenario("point_approach", ParsePointApproach(root)); };
  k.run = [](const Scenario& s, const RunContext& c) {
    return Written(std::expected<PointApproachRuns, core::Error>(RunPointApproachRuns(*s.As<PointApproachConfig>())), c,
                   WritePointApproachOutputs,
                   [](const PointApproachRuns& result) {
                     const bool met = std::all_of(result.tracked.begin(), result.tracked.end(), [](const auto& r) {
                       return r.outcome == core::MissionOutcome::kReachedGoal;
                     });
                     return GoalVerdict{met, "every tracked run reaches the goal"};
                   },
                   {"runs.csv", "frames.csv"});
  };
  return k;
}

}  // namespace homing::scenarios::kinds
