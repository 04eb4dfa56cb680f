#include "homing/scenarios/imperfect_camera.hpp"

#include <cmath>
#include <numbers>

namespace homing::scenarios {

std::expected<void, std::string> ImperfectCamera::Validate() const {
  for (const double k : lens.ToArray()) {
    if (!(std::abs(k) <= kMaxLensTerm))
      return std::unexpected(std::string("render.distortion: every term must be in [-10, 10]"));
  }
  if (!(defocus_sigma_px >= 0.0 && defocus_sigma_px <= kMaxDefocusSigmaPx))
    return std::unexpected(std::string("render.defocus_sigma_px must be in [0, 20]"));
  if (!(motion_blur_px >= 0.0 && motion_blur_px <= kMaxMotionBlurPx))
    return std::unexpected(std::string("render.motion_blur_px must be in [0, 50]"));
  if (!(std::abs(motion_blur_angle_deg) <= kMaxMotionBlurAngleDeg))
    return std::unexpected(std::string("render.motion_blur_angle_deg must be in [-360, 360]"));
  if (auto ok = calibration.Validate(); !ok) return std::unexpected("calibration_error: " + ok.error());
  return {};
}

std::expected<core::Camera, std::string> RenderCamera(const core::Camera& lab, const ImperfectCamera& imperfect) {
  if (imperfect.lens.IsZero()) return lab;
  const auto* pinhole = std::get_if<core::PinholeCamera>(&lab.model());
  if (pinhole == nullptr) return std::unexpected(std::string("render.distortion applies to a pinhole camera only"));
  core::PinholeCamera lensed = *pinhole;
  lensed.distortion = imperfect.lens;
  if (auto ok = lensed.Validate(); !ok) return std::unexpected("render.distortion: " + ok.error());
  return core::Camera(lensed);
}

std::expected<core::Camera, std::string> TrackerCamera(const core::Camera& render, const ImperfectCamera& imperfect) {
  auto told = core::WithCalibrationError(render, imperfect.calibration);
  if (!told) return std::unexpected("calibration_error: " + told.error());
  return told;
}

void ApplyBlur(const ImperfectCamera& imperfect, sim::SensorModel& sensor) {
  sensor.defocus_sigma_px = imperfect.defocus_sigma_px;
  sensor.motion_blur_px = imperfect.motion_blur_px;
  sensor.motion_blur_angle_rad = imperfect.motion_blur_angle_deg * std::numbers::pi / 180.0;
}

}  // namespace homing::scenarios
