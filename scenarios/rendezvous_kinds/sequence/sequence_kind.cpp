#include <fmt/format.h>

#include <algorithm>

#include "homing/scenarios/sequence.hpp"
#include "homing/scenarios/target_file.hpp"

#include "homing/core/pose_io.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/image_files.hpp"
#include "homing/scenarios/kind_run.hpp"
#include "homing/scenarios/reference_checks.hpp"
#include "homing/scenarios/scenario_fields.hpp"

namespace homing::scenarios::kinds {
namespace {

// The frames of a printf pattern or a folder (a video is opened by the run itself).
std::vector<std::filesystem::path> SequenceImages(const SequenceConfig& c) {
  std::error_code ec;
  if (std::filesystem::is_directory(c.images, ec))
    return FilesInNameOrder(c.images, [](const std::filesystem::path& p) { return IsImageFile(p); });
  std::vector<std::filesystem::path> files;
  if (!IsPattern(c.images)) return files;
  for (int k = c.first_frame; c.max_frames <= 0 || k < c.first_frame + c.max_frames; ++k) {
    const std::string f = FrameFile(c.images, k);
    if (f.empty() || !std::filesystem::exists(f, ec)) break;
    files.emplace_back(f);
  }
  return files;
}

void CheckSequence(const YamlFields& root, SequenceConfig& c, InputErrors& out) {
  const auto camera = CheckCamera(root, "camera", c.camera, out);
  if (camera) c.opened_camera = std::make_shared<const core::Camera>(*camera);
  if (auto p = core::ReadPoseFile(c.initial_pose); !p) {
    out.push_back(p.error());
  } else {
    c.opened_initial_pose = std::make_shared<const core::SE3>(*p);
  }
  CheckBands(c.models, out);
  if (!c.mesh.empty()) {
    if (auto m = models::LoadMesh(c.mesh); !m) {
      out.push_back(m.error());
    } else {
      c.opened_mesh = std::make_shared<const models::TriangleMesh>(std::move(*m));
    }
  }
  const auto files = SequenceImages(c);
  std::error_code ec;
  const bool video = !IsPattern(c.images) && std::filesystem::is_regular_file(c.images, ec);
  if (files.empty() && !video) AtField(root, "images", fmt::format("'{}' names no image", c.images), out);
  CheckImages(root, "images", files, camera, out);
}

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
  HOMING_TRY(ReadLargeMotionOptions(root, c.constant_velocity, c.pyramid_levels, nullptr, nullptr, &c.health));
  HOMING_TRY(ReadInitialError(root, c.initial_error));
  if (auto ok = c.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return c;
}

}  // namespace

Kind SequenceKind() {
  Kind k{"sequence", "the tracker on a recorded image sequence", "", {}, {}, {}, {}};
  k.required_yaml =
      "images: \"frames/%04d.png\"\ncamera: \"camera.xml\"\ninitial_pose: \"start.pos\"\n"
      "models: [{cao: \"model.cao\"}]\n";
  k.parse = [](const YamlFields& root) { return AsScenario("sequence", ParseSequence(root)); };
  k.check_files = [](const YamlFields& root, Scenario& s) {
    InputErrors out;
    CheckSequence(root, *s.As<SequenceConfig>(), out);
    return out;
  };
  k.run = [](const Scenario& s, const RunContext& c) {
    std::vector<std::string> files{"frames.csv"};
    if (c.video) files.push_back("overlay.mp4");
    return Written(
        RunSequence(*s.As<SequenceConfig>(), VideoPath(c)), c, WriteSequenceOutputs,
        [](const SequenceRun& r) {
          // A recording's own ground truth (where given) can vouch for the health alone: the
          // seed's accuracy bar is for its rendered approach, not for any user's recording.
          if (!r.has_ground_truth) return GoalVerdict{AllTracked(r), "every frame tracked"};
          return GoalVerdict{AllTracked(r) && std::ranges::none_of(r.frames, FalseConfident),
                             "every frame tracked; none NORMAL beyond 1 % / 2 deg of the ground truth"};
        },
        files);
  };
  return k;
}

}  // namespace homing::scenarios::kinds
