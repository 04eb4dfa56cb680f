#pragma once
// The rover's world (seed 001 section 5): a textured terrain of one of the four types
// with rocks on it, lit by the sun, and the rover's body settled on it. Everything here
// is truth: the scene the renderer draws and the pose the rover really has; the
// flight-like code sees only images, commands and its own estimates.
#include <expected>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/core/se3.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/models/terrain.hpp"
#include "homing/sim/lighting.hpp"

namespace homing::sim {

struct RockPlacement {
  models::RockParams rock;
  double x_m = 0.0, y_m = 0.0;  // site frame
  double yaw_rad = 0.0;
  double sink_fraction = 0.3;  // of the vertical radius below the ground
};

struct RoverBody {  // Rocky 8-like wheel footprint
  double wheelbase_m = 0.8;
  double track_m = 0.7;
  double clearance_m = 0.35;  // body origin above the mean wheel contact
};

struct RoverWorldParams {
  models::TerrainParams terrain;
  std::vector<RockPlacement> rocks;
  RoverBody body;
  double sun_elevation_deg = 45.0;
  double sun_azimuth_deg = 135.0;  // from +x toward +y
  double ambient = 0.06;           // sky light

  std::expected<void, core::InputError> Validate() const;
};

class RoverWorld {
 public:
  static std::expected<RoverWorld, std::string> Create(const RoverWorldParams& params);

  const models::RayScene& scene() const { return *scene_; }
  const RoverWorldParams& params() const { return params_; }
  const Lighting& lighting() const { return lighting_; }
  // Centre of rock i in the site frame (its placement, sunk).
  core::Vec3 RockCentre(int i) const { return rock_poses_.at(i).translation(); }
  const core::SE3& RockPose(int i) const { return rock_poses_.at(i); }
  // The ground's height (terrain only, rocks excluded).
  double GroundHeight(double x_m, double y_m) const { return models::TerrainHeight(params_.terrain, x_m, y_m); }
  // The body frame r (x forward, y left, z up) of a rover at (x, y) with the heading,
  // settled on its four wheel contacts: pitch and roll follow the terrain.
  core::SE3 SettledPose(double x_m, double y_m, double heading_rad) const;
  // First surface hit along a site-frame ray, for placing targets: the point and what it
  // is on (-1 the terrain, else the rock's index).
  struct SurfaceHit {
    core::Vec3 p_s;
    int rock = -1;
  };
  std::optional<SurfaceHit> Intersect(const core::Vec3& origin_s, const core::Vec3& direction_s) const;

 private:
  RoverWorld(RoverWorldParams params, std::unique_ptr<models::RayScene> scene, std::vector<core::SE3> rock_poses);
  RoverWorldParams params_;
  std::unique_ptr<models::RayScene> scene_;
  std::vector<core::SE3> rock_poses_;
  Lighting lighting_;
};

}  // namespace homing::sim
