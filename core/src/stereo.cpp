#include "homing/core/stereo.hpp"

#include <cmath>

namespace homing::core {

std::expected<Triangulation, std::string> TriangulateMidpoint(const Ray& left, const Ray& right) {
  // Minimise |o1 + s d1 - o2 - t d2|: the normal equations of the two ray parameters.
  const Vec3 d1 = left.direction.normalized(), d2 = right.direction.normalized();
  const Vec3 w = left.origin - right.origin;
  const double b = d1.dot(d2), d = d1.dot(w), e = d2.dot(w);
  const double denom = 1.0 - b * b;
  if (!(denom > 1e-14)) return std::unexpected(std::string("rays are parallel"));
  const double s = (b * e - d) / denom;
  const double t = (e - b * d) / denom;
  if (s <= 0.0 || t <= 0.0) return std::unexpected(std::string("rays meet behind a camera"));
  const Vec3 p1 = left.origin + s * d1, p2 = right.origin + t * d2;
  Triangulation out;
  out.point = 0.5 * (p1 + p2);
  out.gap_m = (p1 - p2).norm();
  out.range_m = (out.point - left.origin).norm();
  return out;
}

double FocalLengthPixels(double focal_length_m, double pixel_size_m) { return focal_length_m / pixel_size_m; }

double StereoRangeError(double range_m, double baseline_m, double focal_px, double disparity_error_px) {
  return range_m * range_m / (focal_px * baseline_m) * disparity_error_px;
}

double CrossRangeError(double range_m, double focal_px, double drift_px) { return range_m / focal_px * drift_px; }

double ApproachErrorBudget::TrackingError(double drift_px) const {
  return std::hypot(tracking_range_error_m, drift_error_per_px_m * drift_px);
}

ApproachErrorBudget ComputeApproachErrorBudget(double baseline_m, double focal_px, double start_range_m,
                                               double goal_range_m, double disparity_error_px,
                                               double navigation_error_fraction) {
  ApproachErrorBudget b{};
  b.designation_error_m = StereoRangeError(start_range_m, baseline_m, focal_px, disparity_error_px);
  const double nav = navigation_error_fraction * (start_range_m - goal_range_m);
  b.no_tracking_error_m = std::hypot(b.designation_error_m, nav);
  b.tracking_range_error_m = StereoRangeError(goal_range_m, baseline_m, focal_px, disparity_error_px);
  b.drift_error_per_px_m = CrossRangeError(goal_range_m, focal_px, 1.0);
  return b;
}

}  // namespace homing::core
