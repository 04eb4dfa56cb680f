#include "homing/tracker/target/two_feature_range.hpp"

#include <cmath>

#include <fmt/core.h>

namespace homing::tracker::target {

std::expected<TwoFeatureRange, std::string> TwoFeatureRange::Designate(double distance_m, double separation_px,
                                                                       double k2_rad_per_px) {
  if (!(distance_m > 0.0 && distance_m < 1e4))
    return std::unexpected(fmt::format("the designation's distance must be in (0, 1e4) m (got {})", distance_m));
  if (!(k2_rad_per_px > 0.0 && k2_rad_per_px < 0.1))
    return std::unexpected(fmt::format("k2 must be in (0, 0.1) rad per pixel (got {})", k2_rad_per_px));
  const double beta = k2_rad_per_px * separation_px;
  if (!(beta > 1e-6 && beta < 1.5))
    return std::unexpected(fmt::format("the features must be apart, left to right (separation {} px)", separation_px));
  return TwoFeatureRange(distance_m * std::tan(beta), k2_rad_per_px);  // A = D tan(beta)
}

std::optional<double> TwoFeatureRange::DistanceM(double separation_px) const {
  const double beta = k2_ * separation_px;
  if (!(beta > 1e-6 && beta < 1.5)) return std::nullopt;
  return a_m_ / std::tan(beta);  // D* = A / tan(beta*)
}

std::optional<double> TwoFeatureRange::SmallAngleDistanceM(double separation_px) const {
  if (!(separation_px > 1e-6)) return std::nullopt;
  return C() / separation_px;  // D* = C / (x2 - x1)
}

TwoFeatureGeometry MeasureTwoFeatures(const core::Vec2& p1_px, const core::Vec2& p2_px, double roll_rad) {
  TwoFeatureGeometry g;
  g.dx_px = p2_px.x() - p1_px.x(), g.dy_px = p2_px.y() - p1_px.y();
  g.roll_residual_px = g.dy_px - g.dx_px * std::tan(roll_rad);
  return g;
}

}  // namespace homing::tracker::target
