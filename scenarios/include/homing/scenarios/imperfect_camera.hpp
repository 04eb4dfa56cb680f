#pragma once
// An imperfect camera for the rendezvous scenarios: the renderer's lens
// distortion, the optics' defocus and a motion blur applied by the sensor, and the
// calibration error between the camera that renders and the one the tracker is given.
// All zero: the ideal pinhole the tracker knows exactly (seed 004's lab).
#include <expected>
#include <string>

#include "homing/core/calibration_error.hpp"
#include "homing/core/camera.hpp"
#include "homing/sim/sensor.hpp"

namespace homing::scenarios {

// Bounds of the imperfect camera's fields (Validate; the scenario reader's field checks).
inline constexpr double kMaxLensTerm = 10.0;
inline constexpr double kMaxDefocusSigmaPx = 20.0;
inline constexpr double kMaxMotionBlurPx = 50.0;
inline constexpr double kMaxMotionBlurAngleDeg = 360.0;

struct ImperfectCamera {
  core::Distortion lens;  // added to the lab pinhole's (zero) distortion for rendering
  double defocus_sigma_px = 0.0;
  double motion_blur_px = 0.0;
  double motion_blur_angle_deg = 0.0;
  core::CalibrationError calibration;  // the tracker's camera = the renderer's with this error

  std::expected<void, std::string> Validate() const;
};

// The camera that renders: `lab` with the lens distortion (a pinhole only, where it is non-zero).
std::expected<core::Camera, std::string> RenderCamera(const core::Camera& lab, const ImperfectCamera& imperfect);
// The camera the tracker is given: the render camera with the calibration error.
std::expected<core::Camera, std::string> TrackerCamera(const core::Camera& render, const ImperfectCamera& imperfect);
// The sensor's blur fields set from `imperfect`.
void ApplyBlur(const ImperfectCamera& imperfect, sim::SensorModel& sensor);

}  // namespace homing::scenarios
