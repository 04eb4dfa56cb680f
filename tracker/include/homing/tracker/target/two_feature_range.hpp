#pragma once
// Confidence and range from two tracked features (seed 003 chapter 4, Fig. 7, and its
// hypotheses 2 and 3), for a single forward camera:
//   D* = A / tan(beta*), beta* = k2 (x2 - x1), A = D tan(k2 (x2 - x1)_0): the distance
//   left to the features' centroid from their apparent separation, given the distance D
//   and the separation when they were designated; for small angles D* = C / (x2 - x1)
//   with C = A / k2 (k2: the angle one pixel subtends; on a pinhole camera, whose pixels
//   are linear in tan, the small-angle form is the exact one);
//   dY = y2 - y1, which the camera's roll phi turns with the pair: dY = dX tan(phi) for a
//   level pair; the residual dY - dX tan(phi) and the frame-to-frame change of dY (its
//   slope) flag a feature that jumped to another place.
#include <expected>
#include <optional>
#include <string>

#include "homing/core/types.hpp"

namespace homing::tracker::target {

class TwoFeatureRange {
 public:
  // From the designation: the distance to the features' centroid (m), their horizontal
  // separation then (px) and the angle per pixel (rad).
  static std::expected<TwoFeatureRange, std::string> Designate(double distance_m, double separation_px,
                                                               double k2_rad_per_px);
  // D* (m) from the current separation; nothing when it does not grow from zero.
  std::optional<double> DistanceM(double separation_px) const;
  std::optional<double> SmallAngleDistanceM(double separation_px) const;  // C / (x2 - x1)
  double A_m() const { return a_m_; }
  double C() const { return a_m_ / k2_; }  // m px

 private:
  TwoFeatureRange(double a_m, double k2) : a_m_(a_m), k2_(k2) {}
  double a_m_ = 0.0, k2_ = 0.0;
};

// dY, dX and the roll residual of one frame's two features (1 left, 2 right).
struct TwoFeatureGeometry {
  double dx_px = 0.0, dy_px = 0.0;
  double roll_residual_px = 0.0;  // dY - dX tan(roll)
};
TwoFeatureGeometry MeasureTwoFeatures(const core::Vec2& p1_px, const core::Vec2& p2_px, double roll_rad);

}  // namespace homing::tracker::target
