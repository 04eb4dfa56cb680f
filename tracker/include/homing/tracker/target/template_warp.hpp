#pragma once
// How the target's template must be scaled and rolled before NCC (seed 001 section
// 4.3.1), from the camera models before and after the move (site frame, from the pose
// estimate; any model: a CAHV model's C and H', a pinhole's centre and x axis) and the
// target's 3D position: scale eq. 6, roll eqs. 7-10.
#include <expected>
#include <string>

#include "homing/core/placed_camera.hpp"

namespace homing::tracker::target {

struct TemplateWarpPrediction {
  double scale = 1.0;     // D_old / D_new (> 1 when approaching)
  double roll_rad = 0.0;  // clockwise in the new image (y down) is positive
};

// p_s: the target in the frame of both models. k_m: seed 001's "arbitrary, small
// length" of the adjacent point (5 cm).
std::expected<TemplateWarpPrediction, std::string> PredictTemplateWarp(const core::PlacedCamera& old_cam,
                                                                       const core::PlacedCamera& new_cam,
                                                                       const core::Vec3& p_s, double k_m = 0.05);

}  // namespace homing::tracker::target
