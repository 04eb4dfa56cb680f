#include "validate_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <variant>

#include "homing/core/camera_io.hpp"
#include "homing/core/pose_io.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/scenarios/campaign.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::app {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

using Errors = std::vector<core::InputError>;

std::unexpected<Errors> One(core::InputError e) { return std::unexpected(Errors{std::move(e)}); }

std::expected<std::string, Errors> ValidateCamera(const std::filesystem::path& file) {
  auto camera = core::ReadCamera(file);
  if (!camera) return One(camera.error());
  return std::string("camera model");
}

// A YAML file: a campaign, a scenario, or (with a camera matrix and no kind) a camera.
std::expected<std::string, Errors> ValidateYaml(const std::filesystem::path& file) {
  auto root = scenarios::LoadYamlFile(file);
  if (!root) return One(root.error());
  if (root->Raw("campaign").IsDefined()) {
    auto c = scenarios::LoadCampaign(file);
    if (!c) return One(c.error());
    return fmt::format("campaign of {} runs", c->runs);
  }
  if (!root->Raw("kind").IsDefined() && (root->Raw("camera_matrix").IsDefined() || root->Raw("K").IsDefined()))
    return ValidateCamera(file);
  auto s = scenarios::CheckScenarioFile(file);
  if (!s) return std::unexpected(s.error());
  std::string kind;
  (void)root->Read("kind", kind);
  return fmt::format("scenario ({})", kind);
}

}  // namespace

std::expected<std::string, std::vector<core::InputError>> ValidateFile(const std::filesystem::path& file) {
  const std::string ext = Lower(file.extension().string());
  if (ext == ".cao") {
    auto m = models::ReadCao(file);
    if (!m) return One(m.error());
    return fmt::format(".cao line model: {} points, {} lines, {} faces, {} cylinders, {} circles", m->points.size(),
                       m->lines.size(), m->faces.size(), m->cylinders.size(), m->circles.size());
  }
  if (ext == ".xml" || ext == ".cahv" || ext == ".cahvor" || ext == ".cahvore" || ext == ".cmod")
    return ValidateCamera(file);
  if (ext == ".pos" || ext == ".pose") {
    auto p = core::ReadPoseFile(file);
    if (!p) return One(p.error());
    return std::string("pose");
  }
  if (ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".dae" || ext == ".fbx" || ext == ".gltf" ||
      ext == ".glb" || ext == ".3ds") {
    auto m = models::LoadMesh(file);
    if (!m) return One(m.error());
    return fmt::format("mesh: {} triangles", m->triangles.size());
  }
  return ValidateYaml(file);
}

}  // namespace homing::app
