// `homing validate` and `homing run` open what a scenario names before any work: the
// camera, pose, .cao and mesh files, and every image of a sequence or stereo pairs (that
// it reads, and its size is the calibration's). Every problem is reported.
#include "scenario_references.hpp"

#include <fmt/format.h>

#include <variant>

#include "homing/core/camera_io.hpp"
#include "homing/core/pose_io.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/models/mesh_io.hpp"
#include "image_files.hpp"

namespace homing::scenarios {
namespace {

using Errors = std::vector<core::InputError>;

// An error at the scenario's field (its line), the referenced file's problem as the message.
void At(const YamlFields& root, const std::string& field, const std::string& message, Errors& out) {
  out.push_back(root.ValidationError(field + " " + message));
}

void CheckBands(const std::vector<ModelBand>& bands, Errors& out) {
  for (const ModelBand& band : bands) {
    if (band.cao.empty()) continue;                                        // derived from the mesh
    if (auto m = models::ReadCao(band.cao); !m) out.push_back(m.error());  // at the .cao's own line
  }
}

void CheckTarget(const YamlFields& root, const TargetSpec& t, Errors& out) {
  if (t.builtin()) return;
  if (auto m = models::LoadMesh(t.mesh, {t.scale}); !m) {
    core::InputError e = m.error();
    if (e.line == 0) e = root.ValidationError("target.mesh " + e.ToString());
    out.push_back(e);
  }
  CheckBands(t.models, out);
}

std::optional<core::Camera> CheckCamera(const YamlFields& root, const std::string& field,
                                        const std::filesystem::path& file, Errors& out) {
  auto camera = core::ReadCamera(file);
  if (camera) return *camera;
  core::InputError e = camera.error();
  if (e.line == 0) e = root.ValidationError(field + " " + e.ToString());
  out.push_back(e);
  return std::nullopt;
}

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

void CheckImages(const YamlFields& root, const std::string& field, const std::vector<std::filesystem::path>& files,
                 const std::optional<core::Camera>& camera, Errors& out) {
  int bad = 0;
  for (const auto& f : files) {
    auto image = ReadImage(f);
    std::string problem = image ? "" : image.error();
    if (image && camera && (image->cols != camera->width_px() || image->rows != camera->height_px()))
      problem = fmt::format("{}: {}x{} px, but the camera is {}x{}", f.string(), image->cols, image->rows,
                            camera->width_px(), camera->height_px());
    if (problem.empty()) continue;
    if (++bad <= 5) At(root, field, problem, out);  // the first five; the count says the rest
  }
  if (bad > 5) At(root, field, fmt::format("{} images in all are unreadable or of the wrong size", bad), out);
}

void CheckSequence(const YamlFields& root, const SequenceConfig& c, Errors& out) {
  const auto camera = CheckCamera(root, "camera", c.camera, out);
  if (auto p = core::ReadPoseFile(c.initial_pose); !p) out.push_back(p.error());
  CheckBands(c.models, out);
  if (!c.mesh.empty()) {
    if (auto m = models::LoadMesh(c.mesh); !m) out.push_back(m.error());
  }
  const auto files = SequenceImages(c);
  std::error_code ec;
  const bool video = !IsPattern(c.images) && std::filesystem::is_regular_file(c.images, ec);
  if (files.empty() && !video) At(root, "images", fmt::format("'{}' names no image", c.images), out);
  CheckImages(root, "images", files, camera, out);
}

void CheckStereo(const YamlFields& root, const StereoSequenceSpec& spec, Errors& out) {
  auto s = OpenStereoSequence(spec);
  if (!s) {
    At(root, "left", s.error().ToString(), out);
    return;
  }
  int bad = 0;
  for (std::size_t k = 0; k < s->left.size(); ++k) {
    if (auto pair = ReadStereoPair(*s, k); !pair && ++bad <= 5) At(root, "left", pair.error().ToString(), out);
  }
  if (bad > 5) At(root, "left", fmt::format("{} pairs in all are unreadable or of the wrong size", bad), out);
}

}  // namespace

std::vector<core::InputError> CheckReferences(const YamlFields& root, const Scenario& scenario) {
  Errors out;
  if (const auto* c = scenario.As<OpenLoopConfig>()) {
    CheckTarget(root, c->target, out);
    if (!c->camera_file.empty()) (void)CheckCamera(root, "camera", c->camera_file, out);
  } else if (const auto* c = scenario.As<ClosedLoopConfig>()) {
    CheckTarget(root, c->target, out);
  } else if (const auto* c = scenario.As<TranslationSweepConfig>()) {
    CheckTarget(root, c->target, out);
  } else if (const auto* c = scenario.As<SequenceConfig>()) {
    CheckSequence(root, *c, out);
  } else if (const auto* c = scenario.As<RoverImagesConfig>()) {
    CheckStereo(root, *c, out);
  } else if (const auto* c = scenario.As<VoImagesConfig>()) {
    CheckStereo(root, *c, out);
  }
  return out;
}

}  // namespace homing::scenarios
