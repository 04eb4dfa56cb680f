#include <fmt/format.h>
#include "homing/scenarios/open_loop.hpp"
#include "homing/scenarios/target_file.hpp"

#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/kind_run.hpp"
#include "homing/scenarios/reference_checks.hpp"
#include "homing/scenarios/scenario_fields.hpp"

namespace homing::scenarios::kinds {
namespace {

// initial_error's Monte Carlo: {monte_carlo_starts, converge_within_frames,
// coarse_prior: {range_pct, attitude_deg, anywhere_in_image, seed}}.
std::expected<void, core::InputError> ReadStartMonteCarlo(const YamlFields& root, OpenLoopConfig& c) {
  auto f = root.Child("initial_error");
  if (!f) return std::unexpected(f.error());
  HOMING_TRY(ReadCoarsePrior(*f, c.coarse_prior));
  HOMING_TRY(f->Read("monte_carlo_starts", c.monte_carlo_starts));
  HOMING_TRY(f->Read("converge_within_frames", c.converge_within_frames));  // each with its range
  return {};
}

std::expected<OpenLoopConfig, core::InputError> ParseOpenLoop(const YamlFields& root) {
  OpenLoopConfig c;
  HOMING_TRY(root.AllowOnly({"kind", "name", "seed", "configuration", "rate_hz", "speed_m_s", "trajectory", "target",
                             "render", "max_frames", "initial_error", "calibration_error", "lighting",
                             "switch_models_on_light_change", "tracker", "camera"}));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(root.Read("configuration", c.configuration));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  HOMING_TRY(root.Read("speed_m_s", c.speed_m_s));
  HOMING_TRY(root.Read("max_frames", c.max_frames));
  HOMING_TRY(ReadInitialError(root, c.initial_error, {"monte_carlo_starts", "converge_within_frames", "coarse_prior"}));
  HOMING_TRY(ReadStartMonteCarlo(root, c));
  HOMING_TRY(root.Read("switch_models_on_light_change", c.switch_models_on_light_change));
  HOMING_TRY(ReadLargeMotionOptions(root, c.constant_velocity, c.pyramid_levels, &c.modalities, &c.modality_options,
                                    &c.health));
  std::string camera;
  HOMING_TRY(root.Read("camera", camera));
  if (!camera.empty()) {
    c.camera_file = Resolve(root, camera);
    if (std::error_code ec; !std::filesystem::is_regular_file(c.camera_file, ec))
      return std::unexpected(root.ErrorAt("camera", fmt::format("'{}' does not exist", c.camera_file.string())));
  }
  auto traj = root.Child("trajectory");
  if (!traj) return std::unexpected(traj.error());
  HOMING_TRY(traj->AllowOnly({"start_distance_m", "flyaround_distance_m", "final_distance_m", "approach_angle_deg"}));
  HOMING_TRY(traj->Read("start_distance_m", c.start_distance_m));
  HOMING_TRY(traj->Read("flyaround_distance_m", c.flyaround_distance_m));
  HOMING_TRY(traj->Read("final_distance_m", c.final_distance_m));
  HOMING_TRY(traj->Read("approach_angle_deg", c.approach_angle_deg));
  HOMING_TRY(ReadTarget(root, c.target));
  HOMING_TRY(
      ReadRender(root, c.supersampling, c.read_noise_electrons, c.shot_noise, &c.mli_roughness, &c.imperfect_camera));
  HOMING_TRY(ParseLighting(root, c.lighting));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

}  // namespace

Kind OpenLoopKind() {
  Kind k{"open_loop", "the tracker on a rendered approach against ground truth (seed 004 IV.C)", "", {}, {}, {}, {}};
  k.optional_yaml = kRendezvousOptionalYaml;
  k.parse = [](const YamlFields& root) { return AsScenario("open_loop", ParseOpenLoop(root)); };
  k.check_files = [](const YamlFields& root, Scenario& s) {
    auto& c = *s.As<OpenLoopConfig>();
    InputErrors out;
    CheckTarget(root, c.target, out);
    if (!c.camera_file.empty()) {
      if (auto camera = CheckCamera(root, "camera", c.camera_file, out))
        c.opened_camera = std::make_shared<const core::Camera>(*camera);
    }
    return out;
  };
  k.run = [](const Scenario& s, const RunContext& c) {
    std::vector<std::string> files{"frames.csv"};
    if (c.video) files.push_back("overlay.mp4");
    return Written(
        RunOpenLoop(*s.As<OpenLoopConfig>(), VideoPath(c)), c, WriteOpenLoopOutputs,
        [](const OpenLoopRun& r) {
          return GoalVerdict{AllTracked(r) && MeetsSeedAccuracy(r.frames), kSeedAccuracyRule};
        },
        files);
  };
  return k;
}

}  // namespace homing::scenarios::kinds
