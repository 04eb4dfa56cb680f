#pragma once
// The closed-loop lab's fixed furniture, so that the third-person view looks
// like the seed 004 lab: a dark floor under the rail, the target on a black support from
// its back face down to the floor, and the sun simulator, a large open-fronted lamp tube
// on a stand, placed back along the (first) sun direction. The lamp's tube is wider than
// the target's shadow footprint, so the parallel sun the renderer traces passes through it
// and the fixtures never shadow the target: the chaser's images are those of the bare
// target and arm, with or without them.
#include <expected>
#include <string>

#include "homing/core/se3.hpp"
#include "homing/models/mesh.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/sim/lighting.hpp"

namespace homing::scenarios {

struct LabLayout {
  double floor_y_m = -0.06;  // the world's +y is up; the rail's beam rests on the floor
  double support_length_m = 0.35;
  double lamp_distance_m = 2.4;  // from the target's origin along the sun direction
};

// What was placed (a fixture is left out where it would cross a sun's rays onto the target).
struct LabFixtures {
  bool floor = false, support = false, lamp = false;
};

// target_bounds_o: the target's mesh bounds in its own frame, at wMo in the world; lighting
// directions in the world frame.
std::expected<LabFixtures, std::string> AddLabFixtures(models::RayScene& scene,
                                                       const Eigen::AlignedBox3f& target_bounds_o, const core::SE3& wMo,
                                                       const sim::LightingSchedule& lighting_w,
                                                       const LabLayout& layout = {});

}  // namespace homing::scenarios
