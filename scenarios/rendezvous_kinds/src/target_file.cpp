#include "homing/scenarios/target_file.hpp"

#include <fmt/format.h>

#include "homing/scenarios/homing_try.hpp"
#include "homing/scenarios/scenario_fields.hpp"

namespace homing::scenarios {

std::expected<void, core::InputError> ReadModelBands(const YamlFields& parent, std::vector<ModelBand>& bands,
                                                     bool allow_mesh_edges) {
  auto list = parent.Items("models");
  if (!list) return std::unexpected(list.error());
  std::error_code ec;
  for (const YamlFields& m : *list) {
    if (allow_mesh_edges) {
      HOMING_TRY(m.AllowOnly({"cao", "name", "min_distance_m", "max_distance_m", "sample_step_px", "search_range_px",
                              "max_iterations", "min_valid_fraction", "modalities", "crease_deg", "detail_distance_m",
                              "min_edge_px"}));
    } else {
      HOMING_TRY(m.AllowOnly({"cao", "name", "min_distance_m", "max_distance_m", "sample_step_px", "search_range_px",
                              "max_iterations", "min_valid_fraction", "modalities"}));
    }
    ModelBand model;
    std::string cao;
    HOMING_TRY(m.Read("cao", cao));
    if (cao.empty() && !allow_mesh_edges) return std::unexpected(m.ErrorAt("cao", "required", true));
    if (!cao.empty()) {
      model.cao = m.PathOf(cao);
      if (!m.FileExists(model.cao))
        return std::unexpected(m.ErrorAt("cao", fmt::format("'{}' does not exist", model.cao.string())));
    }
    if (allow_mesh_edges) {  // the mesh-edge fields exist only where a band may derive its edges
      HOMING_TRY(m.Read("crease_deg", model.crease_deg));
      if (!(model.crease_deg > 0 && model.crease_deg < 180))
        return std::unexpected(m.ErrorAt("crease_deg", "must be in (0, 180)"));
      HOMING_TRY(m.Read("detail_distance_m", model.detail_distance_m));
      if (!(model.detail_distance_m >= 0 && model.detail_distance_m < 1e6))
        return std::unexpected(m.ErrorAt("detail_distance_m", "must be in [0, 1e6) m (0: from the band)"));
      HOMING_TRY(m.Read("min_edge_px", model.min_edge_px));
      if (!(model.min_edge_px >= 0 && model.min_edge_px <= 1000))
        return std::unexpected(m.ErrorAt("min_edge_px", "must be in [0, 1000]"));
    }
    HOMING_TRY(m.Read("name", model.name));
    HOMING_TRY(m.Read("min_distance_m", model.min_distance_m));
    HOMING_TRY(m.Read("max_distance_m", model.max_distance_m));
    if (!(model.min_distance_m >= 0 && model.min_distance_m < model.max_distance_m))
      return std::unexpected(m.ErrorAt("max_distance_m", "the band needs 0 <= min_distance_m < max_distance_m"));
    HOMING_TRY(m.Read("sample_step_px", model.sample_step_px));
    if (!(model.sample_step_px >= 1 && model.sample_step_px <= 1000))
      return std::unexpected(m.ErrorAt("sample_step_px", "must be in [1, 1000]"));
    HOMING_TRY(m.Read("search_range_px", model.search_range_px));
    if (model.search_range_px < 1 || model.search_range_px > 100)
      return std::unexpected(m.ErrorAt("search_range_px", "must be in 1..100"));
    HOMING_TRY(m.Read("max_iterations", model.max_iterations));
    if (model.max_iterations < 1 || model.max_iterations > 1000)
      return std::unexpected(m.ErrorAt("max_iterations", "must be in 1..1000"));
    HOMING_TRY(m.Read("min_valid_fraction", model.min_valid_fraction));
    if (!(model.min_valid_fraction >= 0 && model.min_valid_fraction <= 1))
      return std::unexpected(m.ErrorAt("min_valid_fraction", "must be in [0, 1]"));
    HOMING_TRY(ReadModalities(m, model.modalities));
    bands.push_back(model);
  }
  return {};
}

std::expected<void, core::InputError> ReadTarget(const YamlFields& root, TargetSpec& t) {
  auto target = root.Child("target");
  if (!target) return std::unexpected(target.error());
  HOMING_TRY(target->AllowOnly({"mesh", "generate", "scale", "docking_axis", "materials", "models", "wing_angle_deg"}));
  if (target->Raw("generate").IsDefined()) {  // generate: {seed}: a generated satellite
    auto generate = target->Child("generate");
    if (!generate) return std::unexpected(generate.error());
    HOMING_TRY(generate->AllowOnly({"seed"}));
    std::uint64_t seed = 0;
    HOMING_TRY(ReadSeed(*generate, seed));
    t.generate_seed = seed;
  }
  std::string mesh;
  HOMING_TRY(target->Read("mesh", mesh));
  if (!mesh.empty()) {
    t.mesh = target->PathOf(mesh);
    if (!target->FileExists(t.mesh))
      return std::unexpected(target->ErrorAt("mesh", fmt::format("'{}' does not exist", t.mesh.string())));
  }
  HOMING_TRY(target->Read("scale", t.scale));
  if (!(t.scale > 0 && t.scale < 1e6)) return std::unexpected(target->ErrorAt("scale", "must be in (0, 1e6)"));
  HOMING_TRY(target->Read("docking_axis", t.docking_axis_o));
  if (!t.docking_axis_o.allFinite() || !(t.docking_axis_o.norm() > 1e-9))
    return std::unexpected(target->ErrorAt("docking_axis", "must be a finite, non-zero vector"));
  HOMING_TRY(target->Read("wing_angle_deg", t.wing_angle_deg));
  if (!(std::abs(t.wing_angle_deg) <= 180.0))
    return std::unexpected(target->ErrorAt("wing_angle_deg", "must be in [-180, 180]"));
  auto materials = target->Child("materials");
  if (!materials) return std::unexpected(materials.error());
  for (const std::string& name : materials->Keys()) {
    std::string cls;
    HOMING_TRY(materials->Read(name, cls));
    auto c = MaterialClassNamed(cls);
    if (!c) return std::unexpected(materials->ErrorAt(name, c.error()));
    t.material_classes[name] = *c;
  }
  HOMING_TRY(ReadModelBands(*target, t.models, true));
  if (t.generate_seed && t.models.empty()) t.models = MeshDerivedBands();
  if (auto ok = t.Validate(); !ok) return std::unexpected(root.ErrorAtField(ok.error()));
  return {};
}

}  // namespace homing::scenarios
