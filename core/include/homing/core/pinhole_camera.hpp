#pragma once
// Pinhole camera with OpenCV's radial-tangential (and rational) distortion.
// Camera frame: x right, y down, z forward (optical axis); pixel (0,0) is the
// centre of the top-left pixel, as in OpenCV.
#include <array>
#include <expected>
#include <string>

#include "homing/core/camera_ray.hpp"
#include "homing/core/input_error.hpp"

namespace homing::core {

// OpenCV's distortion coefficients (k1, k2, p1, p2, k3, k4, k5, k6): radial
// (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6), tangential p1, p2.
struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0;
  bool IsZero() const;
  // In OpenCV's order (8 entries).
  std::array<double, 8> ToArray() const { return {k1, k2, p1, p2, k3, k4, k5, k6}; }
};

struct PinholeCamera {
  int width_px = 640;
  int height_px = 480;
  double fx = 500.0, fy = 500.0;  // focal lengths in pixels
  double cx = 319.5, cy = 239.5;  // principal point in pixels
  Distortion distortion;

  // Empty when the parameters are usable; otherwise names the bad field and value.
  std::expected<void, core::InputError> Validate() const;

  // Pinhole projection of a point in the camera frame, with its analytic Jacobian.
  std::expected<Projection, ProjectionError> Project(const Vec3& p_C) const;
  // Pixel only (cheaper).
  std::expected<Vec2, ProjectionError> ProjectPoint(const Vec3& p_C) const;

  // Normalised image coordinates (x/z, y/z) -> distorted normalised coordinates, with
  // the 2x2 Jacobian if asked.
  Vec2 Distort(const Vec2& xy, Mat2* J_out_xy = nullptr) const;
  // Inverse of Distort by Newton iteration; fails if it does not converge to 1e-12.
  std::expected<Vec2, ProjectionError> Undistort(const Vec2& xy_distorted) const;

  // Back-projection of a pixel to a unit ray from the origin of the camera frame.
  std::expected<Ray, ProjectionError> Unproject(const Vec2& pixel) const;

  bool InImage(const Vec2& pixel, double margin_px = 0.0) const;
};

}  // namespace homing::core
