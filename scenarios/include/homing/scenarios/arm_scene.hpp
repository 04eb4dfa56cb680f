#pragma once
// The arm as rendered geometry, shaped like the Viper 850: per revolute link a round arm
// from the previous joint's origin to its own and a drum around its joint axis, built once
// in the link's frame (rigid there for revolute DH joints) and posed every frame from the
// forward kinematics; a prismatic joint (the rail) is a fixed beam along its travel with a
// carriage and the arm's pedestal riding on it. In the lab scene the links cast shadows and appear in a
// third-person view, as the hardware would.
#include <expected>
#include <string>
#include <vector>

#include "homing/arm/serial_chain.hpp"
#include "homing/models/ray_scene.hpp"

namespace homing::scenarios {

class ArmInScene {
 public:
  // Adds the links to `scene` (not committed); wMf: the chain's base in the world.
  static std::expected<ArmInScene, std::string> Add(models::RayScene& scene, const arm::SerialChain& chain,
                                                    const core::SE3& wMf, double link_width_m = 0.07);
  // Moves the links to joint positions q (the caller commits the scene).
  void Pose(models::RayScene& scene, const arm::JointVector& q) const;

 private:
  arm::SerialChain chain_;
  core::SE3 wMf_;
  std::vector<int> objects_;  // per joint: its moving object (a prismatic joint's carriage)
};

}  // namespace homing::scenarios
