#include "homing/scenarios/reference_checks.hpp"

#include <fmt/format.h>

#include "homing/core/camera_io.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/scenarios/image_files.hpp"

namespace homing::scenarios {

// An error at the scenario's field (its line), the referenced file's problem as the message.
void AtField(const YamlFields& root, const std::string& field, const std::string& message, InputErrors& out) {
  out.push_back(root.ErrorAtField(core::FieldError(field, message)));
}

void CheckBands(std::vector<ModelBand>& bands, InputErrors& out) {
  for (ModelBand& band : bands) {
    if (band.cao.empty()) continue;  // derived from the mesh
    auto m = models::ReadCao(band.cao);
    if (!m) {
      out.push_back(m.error());  // at the .cao's own line
      continue;
    }
    band.opened_cao = std::make_shared<const models::LineModel>(std::move(*m));
  }
}

void CheckTarget(const YamlFields& root, TargetSpec& t, InputErrors& out) {
  if (t.builtin()) return;
  if (t.generate_seed) {  // no mesh file: only the bands' .cao files, if any
    CheckBands(t.models, out);
    return;
  }
  if (auto m = models::LoadMesh(t.mesh, {t.scale}); !m) {
    core::InputError e = m.error();
    if (e.line == 0) e = root.ErrorAtField(core::FieldError("target.mesh", e.ToString()));
    out.push_back(e);
  } else {
    t.opened_mesh = std::make_shared<const models::TriangleMesh>(std::move(*m));
  }
  CheckBands(t.models, out);
}

std::optional<core::Camera> CheckCamera(const YamlFields& root, const std::string& field,
                                        const std::filesystem::path& file, InputErrors& out) {
  auto camera = core::ReadCamera(file);
  if (camera) return *camera;
  core::InputError e = camera.error();
  if (e.line == 0) e = root.ErrorAtField(core::FieldError(field, e.ToString()));
  out.push_back(e);
  return std::nullopt;
}

void CheckImages(const YamlFields& root, const std::string& field, const std::vector<std::filesystem::path>& files,
                 const std::optional<core::Camera>& camera, InputErrors& out) {
  int bad = 0;
  for (const auto& f : files) {
    auto image = ReadImage(f);
    std::string problem = image ? "" : image.error();
    if (image && camera && (image->cols != camera->width_px() || image->rows != camera->height_px()))
      problem = fmt::format("{}: {}x{} px, but the camera is {}x{}", f.string(), image->cols, image->rows,
                            camera->width_px(), camera->height_px());
    if (problem.empty()) continue;
    if (++bad <= 5) AtField(root, field, problem, out);  // the first five; the count says the rest
  }
  if (bad > 5) AtField(root, field, fmt::format("{} images in all are unreadable or of the wrong size", bad), out);
}

}  // namespace homing::scenarios
