#pragma once
// Point stereo: triangulation of a ray pair with its covariance, and the stereo
// accuracy model of seed 001 (eqs. 1-5) used to budget a targeted approach.
#include <expected>
#include <string>

#include "homing/core/camera_ray.hpp"

namespace homing::core {

struct Triangulation {
  Vec3 point;            // midpoint of the shortest segment between the two rays
  double gap_m = 0.0;    // length of that segment (0 for intersecting rays)
  double range_m = 0.0;  // distance from the first ray's origin to the point
  Mat3 covariance = Mat3::Zero();
};

// Midpoint triangulation. Fails for (near-)parallel rays or a point behind either
// origin.
std::expected<Triangulation, std::string> TriangulateMidpoint(const Ray& left, const Ray& right);

// Triangulates two pixels through two camera models (any model with Unproject, rays
// in a common frame) and propagates an isotropic pixel noise sigma_px on all four
// pixel coordinates to a 3x3 covariance (central differences of the whole chain,
// model-agnostic).
template <typename LeftCamera, typename RightCamera>
std::expected<Triangulation, std::string> TriangulatePixels(const LeftCamera& left, const Vec2& pixel_left,
                                                            const RightCamera& right, const Vec2& pixel_right,
                                                            double sigma_px) {
  auto solve = [&](const Vec2& pl, const Vec2& pr) -> std::expected<Triangulation, std::string> {
    const auto rl = left.Unproject(pl);
    const auto rr = right.Unproject(pr);
    if (!rl) return std::unexpected(std::string("left pixel: ") + std::string(ToString(rl.error())));
    if (!rr) return std::unexpected(std::string("right pixel: ") + std::string(ToString(rr.error())));
    return TriangulateMidpoint(*rl, *rr);
  };
  auto out = solve(pixel_left, pixel_right);
  if (!out) return out;
  constexpr double h = 1e-3;  // px; the chain is smooth at this scale
  Eigen::Matrix<double, 3, 4> J;
  for (int k = 0; k < 4; ++k) {
    Vec2 dl = Vec2::Zero(), dr = Vec2::Zero();
    (k < 2 ? dl : dr)[k % 2] = h;
    const auto plus = solve(pixel_left + dl, pixel_right + dr);
    const auto minus = solve(pixel_left - dl, pixel_right - dr);
    if (!plus || !minus) return std::unexpected(std::string("covariance: triangulation fails next to the pixels"));
    J.col(k) = (plus->point - minus->point) / (2.0 * h);
  }
  out->covariance = sigma_px * sigma_px * J * J.transpose();
  return out;
}

// Seed 001 eq. 2: focal length in pixels from focal length and pixel size (same unit).
double FocalLengthPixels(double focal_length_m, double pixel_size_m);
// Seed 001 eq. 1: stereo down-range error dR = R^2 / (f_p B) * dd.
double StereoRangeError(double range_m, double baseline_m, double focal_px, double disparity_error_px);
// Seed 001 eq. 4: cross-range error of an image drift dx: dR = R / f_p * dx.
double CrossRangeError(double range_m, double focal_px, double drift_px);

// Seed 001 section 4.2: the target approach accuracy budget of a stereo camera pair
// for a traverse from start_range_m to goal_range_m.
struct ApproachErrorBudget {
  double designation_error_m;     // eq. 1 at the start range
  double no_tracking_error_m;     // eq. 3: RSS of designation and navigation error
  double tracking_range_error_m;  // eq. 1 at the goal range
  double drift_error_per_px_m;    // eq. 4 at the goal range, per pixel of drift
  // Eq. 5: RSS of the goal-range stereo error and drift_px pixels of drift.
  double TrackingError(double drift_px) const;
};
ApproachErrorBudget ComputeApproachErrorBudget(double baseline_m, double focal_px, double start_range_m,
                                               double goal_range_m, double disparity_error_px = 1.0,
                                               double navigation_error_fraction = 0.02);

}  // namespace homing::core
