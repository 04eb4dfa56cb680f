#include "homing/sim/rover_world.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "homing/core/so3.hpp"

namespace homing::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

std::expected<void, core::InputError> RoverWorldParams::Validate() const {
  if (auto ok = terrain.Validate(); !ok) return std::unexpected(core::Within("terrain", ok.error()));
  for (std::size_t i = 0; i < rocks.size(); ++i) {
    const auto& r = rocks[i].rock;
    if (!(r.radii_m.minCoeff() > 0.005 && r.radii_m.maxCoeff() < 20.0)) {
      return std::unexpected(core::FieldError(fmt::format("rocks[{}].radii_m", i), "must be in (0.005, 20) m"));
    }
    if (!(r.bumpiness >= 0.0 && r.bumpiness < 0.8) || r.subdivisions < 1 || r.subdivisions > 6) {
      return std::unexpected(
          core::FieldError(fmt::format("rocks[{}]", i), "bumpiness in [0, 0.8), subdivisions in [1, 6]"));
    }
    if (!(std::abs(rocks[i].x_m) < 0.5 * terrain.size_m && std::abs(rocks[i].y_m) < 0.5 * terrain.size_m)) {
      return std::unexpected(core::FieldError(fmt::format("rocks[{}]", i), "lies outside the terrain"));
    }
  }
  if (!(sun_elevation_deg > 0.0 && sun_elevation_deg <= 90.0)) {
    return std::unexpected(
        core::FieldError("sun_elevation_deg", fmt::format("must be in (0, 90] (got {})", sun_elevation_deg)));
  }
  if (!(ambient >= 0.0 && ambient < 1.0))
    return std::unexpected(core::FieldError("ambient", fmt::format("must be in [0, 1) (got {})", ambient)));
  return {};
}

RoverWorld::RoverWorld(RoverWorldParams params, std::unique_ptr<models::RayScene> scene,
                       std::vector<core::SE3> rock_poses)
    : params_(std::move(params)), scene_(std::move(scene)), rock_poses_(std::move(rock_poses)) {
  const double el = params_.sun_elevation_deg * kDeg, az = params_.sun_azimuth_deg * kDeg;
  lighting_.ambient = params_.ambient;
  lighting_.suns.push_back(
      {core::Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)), 1.0, true});
}

std::expected<RoverWorld, std::string> RoverWorld::Create(const RoverWorldParams& params) {
  if (auto ok = params.Validate(); !ok) return std::unexpected(ok.error().ToString());
  auto scene = models::RayScene::Create();
  if (!scene) return std::unexpected(scene.error());
  auto holder = std::make_unique<models::RayScene>(std::move(*scene));
  auto terrain = std::make_shared<const models::TriangleMesh>(models::BuildTerrainMesh(params.terrain));
  if (auto ok = holder->AddObject(terrain, core::SE3(), models::Placement::kFixed); !ok)
    return std::unexpected("terrain: " + ok.error());
  std::vector<core::SE3> poses;
  for (const RockPlacement& r : params.rocks) {
    const double z = models::TerrainHeight(params.terrain, r.x_m, r.y_m) + (1.0 - r.sink_fraction) * r.rock.radii_m.z();
    poses.emplace_back(core::ExpSO3(core::Vec3(0, 0, r.yaw_rad)), core::Vec3(r.x_m, r.y_m, z));
    auto mesh = std::make_shared<const models::TriangleMesh>(models::BuildRockMesh(r.rock));
    if (auto ok = holder->AddObject(mesh, poses.back(), models::Placement::kFixed); !ok)
      return std::unexpected("rock: " + ok.error());
  }
  holder->Commit();
  return RoverWorld(params, std::move(holder), std::move(poses));
}

core::SE3 RoverWorld::SettledPose(double x_m, double y_m, double heading_rad) const {
  const RoverBody& b = params_.body;
  const core::Vec3 f(std::cos(heading_rad), std::sin(heading_rad), 0), l(-f.y(), f.x(), 0);
  auto contact = [&](double along, double across) {
    const core::Vec3 p = core::Vec3(x_m, y_m, 0) + along * f + across * l;
    return core::Vec3(p.x(), p.y(), GroundHeight(p.x(), p.y()));
  };
  const core::Vec3 fl = contact(0.5 * b.wheelbase_m, 0.5 * b.track_m),
                   fr = contact(0.5 * b.wheelbase_m, -0.5 * b.track_m);
  const core::Vec3 rl = contact(-0.5 * b.wheelbase_m, 0.5 * b.track_m),
                   rr = contact(-0.5 * b.wheelbase_m, -0.5 * b.track_m);
  const core::Vec3 x = (0.5 * (fl + fr) - 0.5 * (rl + rr)).normalized();
  const core::Vec3 left = 0.5 * (fl + rl) - 0.5 * (fr + rr);
  const core::Vec3 z = x.cross(left).normalized();
  core::Mat3 R;
  R.col(0) = x, R.col(1) = z.cross(x), R.col(2) = z;
  const core::Vec3 centre = 0.25 * (fl + fr + rl + rr) + b.clearance_m * z;
  return core::SE3(R, centre);
}

std::optional<RoverWorld::SurfaceHit> RoverWorld::Intersect(const core::Vec3& origin_s,
                                                            const core::Vec3& direction_s) const {
  const core::Vec3 d = direction_s.normalized();
  const auto hit = scene_->Intersect(origin_s.cast<float>(), d.cast<float>(), 0.0f, 1e4f);
  if (!hit) return std::nullopt;
  return SurfaceHit{origin_s + double(hit->t) * d, hit->object - 1};  // object 0 is the terrain
}

}  // namespace homing::sim
