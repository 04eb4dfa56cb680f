#include <fmt/format.h>
#include "homing/scenarios/translation_sweep.hpp"

#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/kind_run.hpp"
#include "homing/scenarios/reference_checks.hpp"
#include "homing/scenarios/scenario_fields.hpp"

namespace homing::scenarios::kinds {
namespace {

std::expected<TranslationSweepConfig, core::InputError> ParseTranslationSweep(const YamlFields& root) {
  TranslationSweepConfig c;
  HOMING_TRY(root.AllowOnly({"kind", "name", "seed", "configurations", "distances_m", "axes", "rate_hz", "travel_px",
                             "max_speed_px", "resolution_px", "tracker", "render", "initial_error", "target"}));
  HOMING_TRY(ReadTarget(root, c.target));
  HOMING_TRY(root.Read("name", c.name));
  HOMING_TRY(ReadSeed(root, c.seed));
  HOMING_TRY(ReadInitialError(root, c.initial_error));
  HOMING_TRY(root.Read("configurations", c.configurations));
  HOMING_TRY(root.Read("distances_m", c.distances_m));
  HOMING_TRY(root.Read("axes", c.axes));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  HOMING_TRY(root.Read("travel_px", c.travel_px));
  HOMING_TRY(root.Read("max_speed_px", c.max_speed_px));
  HOMING_TRY(root.Read("resolution_px", c.resolution_px));
  HOMING_TRY(ReadLargeMotionOptions(root, c.constant_velocity, c.pyramid_levels, nullptr, nullptr, &c.health));
  HOMING_TRY(ReadRender(root, c.supersampling, c.read_noise_electrons, c.shot_noise, nullptr));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

}  // namespace

Kind TranslationSweepKind() {
  Kind k{"translation_sweep",
         "the inter-frame translation each configuration follows (seed 004 Table II)",
         "",
         {},
         {},
         {},
         {}};
  k.optional_yaml = kRendezvousTargetOptionalYaml;
  k.parse = [](const YamlFields& root) { return AsScenario("translation_sweep", ParseTranslationSweep(root)); };
  k.check_files = [](const YamlFields& root, Scenario& s) {
    auto& c = *s.As<TranslationSweepConfig>();
    InputErrors out;
    CheckTarget(root, c.target, out);
    return out;
  };
  k.run = [](const Scenario& s, const RunContext& c) {
    return Written(RunTranslationSweep(*s.As<TranslationSweepConfig>()), c, WriteTranslationSweepOutputs,
                   [](const TranslationSweepRun& r) {
                     const bool met = std::all_of(r.limits.begin(), r.limits.end(), [](const auto& l) {
                       return l.seed_px == 0.0 || l.limit_px >= 2.0 * l.seed_px;
                     });
                     return GoalVerdict{met, "every limit at least twice seed 004 Table II's"};
                   },
                   {"trials.csv"});
  };
  return k;
}

}  // namespace homing::scenarios::kinds
