#include "homing/core/camera_ray.hpp"

namespace homing::core {

std::string_view ToString(ProjectionError e) {
  switch (e) {
    case ProjectionError::kBehindCamera:
      return "point is behind the camera";
    case ProjectionError::kOutsideDomain:
      return "point is outside the lens model's domain";
    case ProjectionError::kNoConvergence:
      return "lens model iteration did not converge";
    case ProjectionError::kNotFinite:
      return "input is not finite";
  }
  return "unknown projection error";
}

}  // namespace homing::core
