#include <fmt/format.h>

#include <algorithm>
#include "homing/scenarios/closed_loop.hpp"
#include "homing/scenarios/target_file.hpp"

#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/kind_run.hpp"
#include "homing/scenarios/reference_checks.hpp"
#include "homing/scenarios/scenario_fields.hpp"

namespace homing::scenarios::kinds {
namespace {

std::expected<ClosedLoopConfig, core::InputError> ParseClosedLoop(const YamlFields& root) {
  ClosedLoopConfig c;
  HOMING_TRY(root.AllowOnly({"kind",
                             "name",
                             "seed",
                             "law",
                             "lambda",
                             "rate_hz",
                             "start_distance_m",
                             "approach_angle_deg",
                             "start_offset_deg",
                             "flyaround_distance_m",
                             "final_distance_m",
                             "max_speed_space_m_s",
                             "max_rotation_deg_s",
                             "max_time_s",
                             "lab",
                             "render",
                             "lighting",
                             "initial_error",
                             "calibration_error",
                             "target",
                             "tracker"}));
  HOMING_TRY(ReadTarget(root, c.target));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(ReadInitialError(root, c.initial_error));
  auto tracker = root.Child("tracker");
  if (!tracker) return std::unexpected(tracker.error());
  HOMING_TRY(
      tracker->AllowOnly(std::vector<std::string>(std::begin(kTrackerHealthKeys), std::end(kTrackerHealthKeys))));
  HOMING_TRY(ReadTrackerHealth(*tracker, c.health));
  HOMING_TRY(root.Read("law", c.law));
  HOMING_TRY(root.Read("lambda", c.lambda));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  HOMING_TRY(root.Read("start_distance_m", c.start_distance_m));
  HOMING_TRY(root.Read("approach_angle_deg", c.approach_angle_deg));
  HOMING_TRY(root.Read("start_offset_deg", c.start_offset_deg));
  HOMING_TRY(root.Read("flyaround_distance_m", c.flyaround_distance_m));
  HOMING_TRY(root.Read("final_distance_m", c.final_distance_m));
  HOMING_TRY(root.Read("max_speed_space_m_s", c.max_speed_space_m_s));
  HOMING_TRY(root.Read("max_rotation_deg_s", c.max_rotation_deg_s));
  HOMING_TRY(root.Read("max_time_s", c.max_time_s));
  auto lab = root.Child("lab");
  if (!lab) return std::unexpected(lab.error());
  HOMING_TRY(lab->AllowOnly({"rail_length_m", "mockup_position_m"}));
  HOMING_TRY(lab->Read("rail_length_m", c.rail_length_m));
  HOMING_TRY(lab->Read("mockup_position_m", c.mockup_position_m));
  if (!(c.rail_length_m > 0 && c.rail_length_m <= 10.0))
    return std::unexpected(lab->ErrorAt("rail_length_m", "must be in (0, 10] m"));
  if (!c.mockup_position_m.allFinite())
    return std::unexpected(lab->ErrorAt("mockup_position_m", "must be three finite numbers"));
  HOMING_TRY(ReadRender(root, c.supersampling, c.read_noise_electrons, c.shot_noise, nullptr, &c.imperfect_camera));
  HOMING_TRY(ParseLighting(root, c.lighting));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

}  // namespace

Kind ClosedLoopKind() {
  Kind k{"closed_loop",
         "the 2 1/2 D servo flying the three approach phases on the arm (seed 004 IV.E)",
         "",
         {},
         {},
         {},
         {}};
  k.optional_yaml = kRendezvousOptionalYaml;
  k.parse = [](const YamlFields& root) { return AsScenario("closed_loop", ParseClosedLoop(root)); };
  k.check_files = [](const YamlFields& root, Scenario& s) {
    auto& c = *s.As<ClosedLoopConfig>();
    InputErrors out;
    CheckTarget(root, c.target, out);
    return out;
  };
  k.run = [](const Scenario& s, const RunContext& c) {
    std::vector<std::string> files{"frames.csv"};
    if (c.video) files.insert(files.end(), {"overlay.mp4", "lab.mp4"});
    return Written(
        RunClosedLoop(*s.As<ClosedLoopConfig>(), c.video ? c.out_dir : std::filesystem::path()), c,
        WriteClosedLoopOutputs,
        [](const ClosedLoopRun& r) {
          // The targets the summary states (app/src/run_report.cpp's closed-loop rows).
          const bool none_false_confident =
              std::ranges::none_of(r.frames, [](const ClosedLoopFrame& f) { return FalseConfident(f.record); });
          return GoalVerdict{r.converged && r.final_t_m <= 0.001 && r.final_r_deg <= 0.5 &&
                                 r.joint_limit_violations == 0 && none_false_confident,
                             "docked (the servo converged) within 1 mm and 0.5 deg, no joint limit violated, none "
                             "NORMAL beyond 1 % / 2 deg"};
        },
        files);
  };
  return k;
}

}  // namespace homing::scenarios::kinds
