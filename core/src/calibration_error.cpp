#include "homing/core/calibration_error.hpp"

#include <fmt/format.h>

#include <cmath>

namespace homing::core {

std::expected<void, core::InputError> CalibrationError::Validate() const {
  if (!(std::abs(focal_pct) <= kMaxFocalErrorPct))
    return std::unexpected(
        core::FieldError("focal_pct", fmt::format("must be in [-{0}, {0}] (got {1})", kMaxFocalErrorPct, focal_pct)));
  if (!principal_point_px.allFinite() || !(principal_point_px.cwiseAbs().maxCoeff() <= kMaxPrincipalPointErrorPx))
    return std::unexpected(core::FieldError("principal_point_px",
                                            fmt::format("must be finite and within {} px", kMaxPrincipalPointErrorPx)));
  if (!(std::abs(k1_pct) <= kMaxK1ErrorPct))
    return std::unexpected(
        core::FieldError("k1_pct", fmt::format("must be in [-{0}, {0}] (got {1})", kMaxK1ErrorPct, k1_pct)));
  return {};
}

std::expected<Camera, std::string> WithCalibrationError(const Camera& camera, const CalibrationError& error) {
  if (auto ok = error.Validate(); !ok) return std::unexpected(ok.error().ToString());
  if (error.IsZero()) return camera;
  const auto* pinhole = std::get_if<PinholeCamera>(&camera.model());
  if (pinhole == nullptr) return std::unexpected(std::string("a calibration error applies to a pinhole camera only"));
  PinholeCamera told = *pinhole;
  told.fx *= 1.0 + 0.01 * error.focal_pct;
  told.fy *= 1.0 + 0.01 * error.focal_pct;
  told.cx += error.principal_point_px.x();
  told.cy += error.principal_point_px.y();
  told.distortion.k1 *= 1.0 + 0.01 * error.k1_pct;
  if (auto ok = told.Validate(); !ok) return std::unexpected(ok.error().ToString());
  return Camera(told);
}

}  // namespace homing::core
