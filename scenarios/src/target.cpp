#include "homing/scenarios/target.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "homing/models/cao_io.hpp"
#include "homing/models/mesh_edges.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/models/satellite.hpp"
#include "homing/tracker/edge/presets.hpp"

namespace homing::scenarios {
namespace {

using core::Vec3;

models::LineModel Transformed(models::LineModel m, const core::SE3& dMo) {
  for (Vec3& p : m.points) p = dMo * p;
  return m;
}

models::TriangleMesh Transformed(models::TriangleMesh m, const core::SE3& dMo) {
  const Eigen::Matrix3f R = dMo.rotation().cast<float>();
  const Eigen::Vector3f t = dMo.translation().cast<float>();
  for (auto& v : m.vertices) v = R * v + t;
  for (auto& n : m.vertex_normals) n = R * n;
  return m;
}

}  // namespace

double CentralFocalPx(const core::Camera& camera, int axis) {
  const Vec3 step = axis == 0 ? Vec3(1e-4, 0, 0) : Vec3(0, 1e-4, 0);
  const auto a = camera.ProjectPoint(Vec3(0, 0, 1) - step), b = camera.ProjectPoint(Vec3(0, 0, 1) + step);
  return a && b ? (*b - *a).norm() / 2e-4 : 0.0;
}

namespace {

// A band's edges from the mesh: its creases at the detail of the band's distance.
std::expected<models::LineModel, core::Error> MeshLevel(const ModelBand& m, const models::TriangleMesh* mesh_d,
                                                        double focal_px) {
  if (mesh_d == nullptr || !(focal_px > 0))
    return std::unexpected(core::Error::BadInput(
        fmt::format("models: band '{}' has no .cao; deriving its edges needs the target's mesh and camera", m.name)));
  const double d = m.detail_distance_m > 0  ? m.detail_distance_m
                   : m.max_distance_m < 1e8 ? m.max_distance_m
                                            : 2.0 * m.min_distance_m;
  models::DetailParams detail;
  detail.focal_px = focal_px;
  detail.distance_m = std::max(d, 0.05);
  detail.min_length_px = m.min_edge_px;
  detail.min_separation_px = m.search_range_px;  // closer than the search range: one of them
  return models::PruneForDistance(models::CreaseEdges(*mesh_d, {m.crease_deg}), detail);
}

}  // namespace

std::expected<std::vector<tracker::ModelLevel>, core::Error> ReadModelLevels(const std::vector<ModelBand>& bands,
                                                                             const core::SE3& dMo,
                                                                             const models::TriangleMesh* mesh_d,
                                                                             double focal_px) {
  std::vector<tracker::ModelLevel> levels;
  for (const ModelBand& m : bands) {
    auto model =
        m.cao.empty() ? MeshLevel(m, mesh_d, focal_px) : [&]() -> std::expected<models::LineModel, core::Error> {
      auto cao = models::ReadCao(m.cao);
      if (!cao) return std::unexpected(core::Error::BadInput(cao.error()));
      return Transformed(std::move(*cao), dMo);
    }();
    if (!model) return std::unexpected(model.error());
    const std::string name = !m.name.empty() ? m.name : m.cao.empty() ? "mesh_edges" : m.cao.stem().string();
    tracker::ModelLevel level{name, std::move(*model), m.min_distance_m, m.max_distance_m, {}, m.modalities};
    level.params.sample_step_px = m.sample_step_px;
    level.params.search_range_px = m.search_range_px;
    level.params.max_iterations = m.max_iterations;
    levels.push_back(std::move(level));
  }
  return levels;
}

std::expected<models::MaterialClass, std::string> MaterialClassNamed(const std::string& name) {
  using models::MaterialClass;
  static const std::pair<const char*, MaterialClass> kNames[] = {
      {"diffuse", MaterialClass::kDiffuse}, {"white", MaterialClass::kWhitePaint}, {"mli", MaterialClass::kMli},
      {"solar", MaterialClass::kSolarCell}, {"metal", MaterialClass::kMetal},      {"black", MaterialClass::kBlack}};
  for (const auto& [n, c] : kNames)
    if (name == n) return c;
  return std::unexpected(fmt::format("unknown material class '{}' (diffuse, white, mli, solar, metal, black)", name));
}

std::expected<void, std::string> TargetSpec::Validate() const {
  if (!(scale > 0 && scale < 1e6))
    return std::unexpected(fmt::format("target.scale must be in (0, 1e6) (got {})", scale));
  if (!docking_axis_o.allFinite() || !(docking_axis_o.norm() > 1e-9))
    return std::unexpected(std::string("target.docking_axis must be a non-zero vector"));
  if (!builtin() && models.empty())
    return std::unexpected(std::string("target.models: a mesh needs its bands (at least one; .cao or from the mesh)"));
  if (builtin() && (!models.empty() || !material_classes.empty() || scale != 1.0 || docking_axis_o != Vec3(0, 0, 1)))
    return std::unexpected(std::string("target: models, materials, scale and docking_axis need a target.mesh"));
  if (!builtin() && wing_angle_deg != 0.0)
    return std::unexpected(std::string("target.wing_angle_deg: the built-in mock-up's only"));
  return {};
}

core::SE3 DockingFrame(const Vec3& axis_o) {
  const Vec3 z = axis_o.normalized();
  Vec3 up = Vec3::UnitY() - Vec3::UnitY().dot(z) * z;
  if (up.norm() < 1e-6) up = Vec3::UnitZ() - Vec3::UnitZ().dot(z) * z;  // the axis is +-y
  const Vec3 y = up.normalized(), x = y.cross(z);
  core::Mat3 oRd;
  oRd << x, y, z;
  return core::SE3(oRd.transpose(), Vec3::Zero());
}

std::expected<Target, core::Error> LoadTarget(const TargetSpec& spec, const core::Camera* camera) {
  if (auto ok = spec.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  Target t;
  if (spec.builtin()) {
    models::SatelliteParams p;
    p.wing_angle_rad = spec.wing_angle_deg * core::kDeg;
    t.name = "mockup";
    t.mesh = std::make_shared<const models::TriangleMesh>(models::BuildSatelliteMesh(p));
    t.c1 = tracker::edge::PresetC1(models::BuildSatelliteDetailedModel(p));
    t.c2 = tracker::edge::PresetC2(models::BuildSatelliteFarModel(p), models::BuildSatelliteNearModel(p));
  } else {
    auto mesh = models::LoadMesh(spec.mesh, {spec.scale});
    if (!mesh) return std::unexpected(core::Error::BadInput(mesh.error()));
    for (const auto& [name, cls] : spec.material_classes) {
      const auto it = std::find_if(mesh->materials.begin(), mesh->materials.end(),
                                   [&](const models::Material& m) { return m.name == name; });
      if (it == mesh->materials.end())
        return std::unexpected(core::Error::BadInput(
            fmt::format("{}: target.materials: the mesh has no material '{}'", spec.mesh.string(), name)));
      it->material_class = cls;
    }
    t.dMo = DockingFrame(spec.docking_axis_o);
    t.name = spec.mesh.stem().string();
    t.mesh = std::make_shared<const models::TriangleMesh>(Transformed(std::move(*mesh), t.dMo));
    auto levels = ReadModelLevels(spec.models, t.dMo, t.mesh.get(), camera ? CentralFocalPx(*camera) : 0.0);
    if (!levels) return std::unexpected(levels.error());
    t.c1 = t.c2 = std::move(*levels);
  }
  t.approach_face_z_m = t.mesh->Bounds().max().z();
  return t;
}

}  // namespace homing::scenarios
