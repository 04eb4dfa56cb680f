#include <fmt/format.h>

#include <memory>

#include "homing/models/face_mesh.hpp"
#include "homing/tracker/klt/klt_modality.hpp"

namespace homing::tracker::klt {
namespace {

// The scene the band's points are back-projected onto: the caller's mesh, or one made
// from the band's own faces (kept alive by the modality).
std::shared_ptr<const models::RayScene> KltScene(const models::RayScene* scene, const models::LineModel& model) {
  if (scene != nullptr) return std::shared_ptr<const models::RayScene>(std::shared_ptr<void>(), scene);
  auto own = models::RayScene::Create();
  if (!own) return nullptr;
  auto mesh = std::make_shared<const models::TriangleMesh>(models::MeshFromFaces(model));
  if (!own->AddObject(mesh, core::SE3())) return nullptr;
  own->Commit();
  return std::make_shared<const models::RayScene>(std::move(*own));
}

}  // namespace

const core::OptionTable<KltParams>& KltFields() {
  static const core::OptionTable<KltParams> table = [] {
    core::OptionTable<KltParams> t;
    t.Integer("max_points", &KltParams::max_points, 1, 100000, "points", "detected at most");
    t.Real("quality", &KltParams::quality, 1e-6, 0.999, "", "Shi-Tomasi quality level");
    t.Real("min_distance_px", &KltParams::min_distance_px, 1.0, 1000.0, "px", "between detected points");
    t.Integer("window_px", &KltParams::window_px, 3, 101, "px", "Lucas-Kanade window (odd)");
    t.Integer("pyramid_levels", &KltParams::pyramid_levels, 0, 6, "levels", "Lucas-Kanade pyramid");
    t.Integer("mask_border_px", &KltParams::mask_border_px, 0, 100, "px", "no point this close to a silhouette");
    t.Real("redetect_fraction", &KltParams::redetect_fraction, 0.0, 1.0, "",
           "detect again below this fraction of the detected points");
    t.Real("max_residual_px", &KltParams::max_residual_px, 0.001, 1000.0, "px",
           "a point farther from its projection after the update is dropped");
    t.Real("forward_backward_px", &KltParams::forward_backward_px, 0.001, 100.0, "px",
           "a track whose way back misses its start by more is dropped");
    t.Real("sigma_px", &KltParams::sigma_px, 1e-6, 100.0, "px", "a point's residual standard deviation");
    t.Boolean("reproject_every_frame", &KltParams::reproject_every_frame,
              "back-project the points at every refined pose (false: keep the detection's model point)");
    return t;
  }();
  return table;
}

ModalityEntry KltModalityEntry() {
  ModalityEntry e;
  e.name = "klt";
  e.summary = "KLT points on the model's faces, tracked by pyramidal Lucas-Kanade (ViSP's EDGE+KLT hybrid)";
  e.fields = KltFields().Fields();
  e.make = [](const ModalityBuild& b) -> std::expected<std::unique_ptr<Modality>, core::InputError> {
    auto params = KltFields().Apply(b.options, {}, "klt.");
    if (!params) return std::unexpected(params.error());
    if (auto ok = params->Validate(); !ok) return std::unexpected(core::Within("klt", ok.error()));
    auto scene = KltScene(b.scene, b.level.model);
    if (!scene) return std::unexpected(core::InputError{{}, 0, 0, "klt", "no ray scene for back-projection"});
    return std::make_unique<KltModality>(*params, b.camera, std::move(scene));
  };
  return e;
}

}  // namespace homing::tracker::klt
