#include "homing/servo/proportional_steering.hpp"

namespace homing::servo {

double ProportionalSteeringRad(std::span<const core::Vec2> features_px, double image_centre_x_px, double k1,
                               double k2_rad_per_px) {
  if (features_px.empty()) return 0.0;
  double mean_x = 0.0;
  for (const core::Vec2& p : features_px) mean_x += (p.x() - image_centre_x_px) / features_px.size();
  return k1 * k2_rad_per_px * mean_x;  // seed 003: alpha_t = k1 k2 sum x_{i,t-1} / N
}

}  // namespace homing::servo
