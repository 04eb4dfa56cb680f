#include "homing/models/space_scaling.hpp"

#include <cmath>
#include <numbers>

namespace homing::models {

double SpaceScaling::LabFocalPx(int width_px) const {
  const double f_flight = 0.5 * width_px / std::tan(0.5 * flight_fov_deg * std::numbers::pi / 180.0);
  return f_flight * distance_ratio / model_scale;
}

core::PinholeCamera SpaceScaling::LabCamera(int width_px, int height_px) const {
  core::PinholeCamera c;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx = c.fy = LabFocalPx(width_px);
  c.cx = (width_px - 1) / 2.0;
  c.cy = (height_px - 1) / 2.0;
  return c;
}

}  // namespace homing::models
