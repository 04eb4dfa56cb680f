#pragma once
// An imperfect calibration: the camera a tracker is told it has, off the one
// that made the images by a relative focal-length error, a principal-point offset and a
// relative error of the first radial distortion term, as a calibration leaves them.
#include <expected>
#include <string>

#include "homing/core/camera.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/types.hpp"

namespace homing::core {

// Bounds of a plausible calibration error (Validate; the scenario reader's field checks).
inline constexpr double kMaxFocalErrorPct = 50.0;
inline constexpr double kMaxPrincipalPointErrorPx = 1000.0;
inline constexpr double kMaxK1ErrorPct = 1000.0;

struct CalibrationError {
  double focal_pct = 0.0;                  // fx, fy scaled by (1 + focal_pct / 100)
  Vec2 principal_point_px = Vec2::Zero();  // added to (cx, cy)
  double k1_pct = 0.0;                     // k1 scaled by (1 + k1_pct / 100)

  std::expected<void, core::InputError> Validate() const;
  bool IsZero() const { return focal_pct == 0.0 && principal_point_px.isZero() && k1_pct == 0.0; }
};

// `camera` with the error applied; a pinhole model only (the others' calibrations have
// other parameters), unless the error is zero.
std::expected<Camera, std::string> WithCalibrationError(const Camera& camera, const CalibrationError& error);

}  // namespace homing::core
