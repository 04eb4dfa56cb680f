#include "homing/scenarios/lab_fixtures.hpp"

#include <algorithm>
#include <memory>

#include "homing/models/mesh_primitives.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec3;

constexpr int kSegments = 32;
constexpr double kSupportRadius = 0.02;
constexpr double kLampLength = 0.45;
constexpr double kLampWall = 0.03;

int Material(models::TriangleMesh& m, const std::string& name, float albedo, float specular) {
  const int i = m.MaterialIndex(name);
  m.materials[i].albedo = albedo, m.materials[i].specular = specular;
  return i;
}

// The radius around the target's origin that holds its bounds (its sun shadow footprint).
double FootprintRadius(const Eigen::AlignedBox3f& b) {
  double r = 0.0;
  for (int i = 0; i < 8; ++i) r = std::max(r, double(b.corner(static_cast<Eigen::AlignedBox3f::CornerType>(i)).norm()));
  return r;
}

std::vector<Vec3> SunDirections(const sim::LightingSchedule& lighting) {
  std::vector<Vec3> d;
  for (const auto& e : lighting.entries)
    for (const auto& sun : e.lighting.suns) d.push_back(sun.direction_w.normalized());
  return d;
}

// The sun simulator: an open tube (no back, no lens) around the sun's line through the
// target, wider than the target's footprint, with a stand to the floor.
models::TriangleMesh Lamp(const Vec3& centre_w, const Vec3& dir_w, double inner_radius, double floor_y) {
  models::TriangleMesh m;
  Material(m, "metal_lamp_housing", 0.35f, 0.6f);
  const Vec3 helper = std::abs(dir_w.y()) < 0.9 ? Vec3::UnitY() : Vec3::UnitX();
  const Vec3 x = helper.cross(dir_w).normalized(), y = dir_w.cross(x);
  core::Mat3 R;
  R << x, y, dir_w;
  const SE3 tube(R, centre_w - 0.5 * kLampLength * dir_w);
  models::AddRing(m, tube, inner_radius, inner_radius + kLampWall, kLampLength, 4 * kSegments, "metal_lamp_housing",
                  "sun_lamp");
  // The stand: from under the tube's rim straight down.
  const Vec3 down = -Vec3::UnitY();
  const Vec3 rim = centre_w + (inner_radius + kLampWall) * (down - down.dot(dir_w) * dir_w).normalized();
  if (rim.y() > floor_y)
    models::AddCylinderBetween(m, rim, Vec3(rim.x(), floor_y, rim.z()), 0.03, kSegments, "black_lamp_stand",
                               "sun_lamp_stand");
  return m;
}

}  // namespace

std::expected<LabFixtures, std::string> AddLabFixtures(models::RayScene& scene, const Eigen::AlignedBox3f& bounds_o,
                                                       const SE3& wMo, const sim::LightingSchedule& lighting,
                                                       const LabLayout& layout) {
  LabFixtures placed;
  const std::vector<Vec3> suns = SunDirections(lighting);
  models::TriangleMesh fixed;
  // A floor only where every sun shines from above it (else it would shadow the target).
  placed.floor = std::all_of(suns.begin(), suns.end(), [](const Vec3& d) { return d.y() > 0.05; });
  if (placed.floor) {
    Material(fixed, "floor_dark", 0.06f, 0.02f);
    models::AddBox(fixed, SE3(core::Mat3::Identity(), Vec3(0.0, layout.floor_y_m - 0.01, 1.0)), Vec3(4.0, 0.01, 4.0),
                   "floor_dark", "floor");
  }
  // The support: a black beam from the target's back face, then a post to the floor.
  Material(fixed, "black_support", 0.04f, 0.0f);
  const Vec3 back_o(bounds_o.center().x(), bounds_o.center().y(), bounds_o.min().z());
  const Vec3 a = wMo * back_o, b = a + layout.support_length_m * (wMo.rotation() * -Vec3::UnitZ());
  models::AddCylinderBetween(fixed, a, b, kSupportRadius, kSegments, "black_support", "support");
  models::AddCylinderBetween(fixed, b, Vec3(b.x(), layout.floor_y_m, b.z()), kSupportRadius, kSegments, "black_support",
                             "support_post");
  placed.support = true;
  // The lamp: along the sun's one direction (a schedule whose sun moves gets none).
  const bool one_direction = !suns.empty() && std::all_of(suns.begin(), suns.end(), [&](const Vec3& d) {
    return (d - suns.front()).norm() < 1e-9;
  });
  if (one_direction) {
    const double r_in = 1.2 * FootprintRadius(bounds_o) + 0.02;
    fixed.Append(Lamp(wMo.translation() + layout.lamp_distance_m * suns.front(), suns.front(), r_in, layout.floor_y_m),
                 SE3());
    placed.lamp = true;
  }
  auto id =
      scene.AddObject(std::make_shared<const models::TriangleMesh>(std::move(fixed)), SE3(), models::Placement::kFixed);
  if (!id) return std::unexpected(id.error());
  return placed;
}

}  // namespace homing::scenarios
