#include "homing/models/space_scaling.hpp"

#include <cmath>
#include <numbers>

namespace homing::models {

double SpaceScaling::LabFocalPx(int width_px) const {
  const double f_flight = 0.5 * width_px / std::tan(0.5 * flight_fov_deg * std::numbers::pi / 180.0);
  return f_flight * distance_ratio / model_scale;
}

}  // namespace homing::models
