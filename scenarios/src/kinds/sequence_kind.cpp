#include <fmt/format.h>
#include "../target_file.hpp"
#include "homing/scenarios/sequence.hpp"

#include "../homing_try.hpp"
#include "../scenario_fields.hpp"
#include "kind_run.hpp"

namespace homing::scenarios::kinds {
namespace {

// Paths in a scenario are relative to the scenario file's folder.

std::expected<SequenceConfig, core::InputError> ParseSequence(const YamlFields& root) {
  SequenceConfig c;
  HOMING_TRY(root.AllowOnly({"kind", "name", "images", "camera", "models", "initial_pose", "ground_truth", "mesh",
                             "first_frame", "max_frames", "rate_hz", "tracker", "initial_error"}));
  HOMING_TRY(root.Read("name", c.name));
  std::string images, camera, initial_pose, ground_truth, mesh;
  HOMING_TRY(root.Read("images", images));
  HOMING_TRY(root.Read("camera", camera));
  HOMING_TRY(root.Read("initial_pose", initial_pose));
  HOMING_TRY(root.Read("ground_truth", ground_truth));
  HOMING_TRY(root.Read("mesh", mesh));
  HOMING_TRY(root.Read("first_frame", c.first_frame));
  HOMING_TRY(root.Read("max_frames", c.max_frames));
  HOMING_TRY(root.Read("rate_hz", c.rate_hz));
  std::error_code ec;
  auto require_file = [&](const char* key, const std::string& value,
                          std::filesystem::path& out) -> std::expected<void, core::InputError> {
    if (value.empty()) return std::unexpected(root.ErrorAt(key, "required", true));
    out = Resolve(root, value);
    if (!root.FileExists(out))
      return std::unexpected(root.ErrorAt(key, fmt::format("'{}' does not exist", out.string())));
    return {};
  };
  if (images.empty())
    return std::unexpected(root.ErrorAt("images", "required (a printf pattern, a folder or a video)"));
  c.images = Resolve(root, images).string();
  HOMING_TRY(require_file("camera", camera, c.camera));
  HOMING_TRY(require_file("initial_pose", initial_pose, c.initial_pose));
  if (!mesh.empty()) HOMING_TRY(require_file("mesh", mesh, c.mesh));
  if (!ground_truth.empty()) c.ground_truth = Resolve(root, ground_truth).string();
  HOMING_TRY(ReadModelBands(root, c.models));
  if (c.models.empty()) return std::unexpected(root.ErrorAt("models", "at least one model: [{cao: file.cao}]"));
  HOMING_TRY(ReadLargeMotionOptions(root, c.constant_velocity, c.pyramid_levels));
  HOMING_TRY(ReadInitialError(root, c.initial_error));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ValidationError(ok.error()));
  return c;
}

}  // namespace

Kind SequenceKind() {
  Kind k{"sequence", "the tracker on a recorded image sequence", "", {}, {}};
  k.required_yaml =
      "images: \"frames/%04d.png\"\ncamera: \"camera.xml\"\ninitial_pose: \"start.pos\"\n"
      "models: [{cao: \"model.cao\"}]\n";
  k.parse = [](const YamlFields& root) { return AsScenario("sequence", ParseSequence(root)); };
  k.run = [](const Scenario& s, const RunContext& c) {
    std::vector<std::string> files{"frames.csv"};
    if (c.video) files.push_back("overlay.mp4");
    return Written(
        RunSequence(*s.As<SequenceConfig>(), VideoPath(c)), c, WriteSequenceOutputs,
        [](const SequenceRun& r) {
          return GoalVerdict{AllTracked(r), "every frame tracked"};
        },
        files);
  };
  return k;
}

}  // namespace homing::scenarios::kinds
