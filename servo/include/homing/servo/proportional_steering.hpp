#pragma once
// The proportional steering law of seed 003 (chapter 4): the steering angle toward the
// tracked features' centroid, alpha = k1 k2 (1/N) sum x_i, with x_i the i-th feature's
// horizontal offset from the image centre (px, right positive), k1 the controller's gain
// and k2 the angle one pixel subtends (rad): a first-order estimate of the heading error.
// Positive alpha turns toward +x in the image (to the right).
#include <span>

#include "homing/core/types.hpp"

namespace homing::servo {

double ProportionalSteeringRad(std::span<const core::Vec2> features_px, double image_centre_x_px, double k1,
                               double k2_rad_per_px);

}  // namespace homing::servo
