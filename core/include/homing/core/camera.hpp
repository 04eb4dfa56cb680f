#pragma once
// The one camera type of homing: any of core's models (pinhole with OpenCV distortion,
// CAHV, CAHVOR, CAHVORE) behind one value type, defined in its own camera frame (x right,
// y down, z forward; for a CAHV model the frame its C, A, H, V are given in). The
// renderer, the trackers, stereo and the servo's features all take this type, so a
// rover's CAHVOR navcam is tracked the same way as the chaser's pinhole.
#include <expected>
#include <string>
#include <utility>
#include <variant>

#include "homing/core/cahv_camera.hpp"
#include "homing/core/camera_ray.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/pinhole_camera.hpp"

namespace homing::core {

class Camera {
 public:
  using Model = std::variant<PinholeCamera, CahvCamera, CahvorCamera, CahvoreCamera>;

  Camera() = default;                                        // the default pinhole (640x480, f = 500 px)
  Camera(PinholeCamera model) : model_(std::move(model)) {}  // NOLINT: a model is a camera
  Camera(CahvCamera model) : model_(std::move(model)) {}     // NOLINT
  Camera(CahvorCamera model) : model_(std::move(model)) {}   // NOLINT
  Camera(CahvoreCamera model) : model_(std::move(model)) {}  // NOLINT

  int width_px() const { return SizePx().first; }
  int height_px() const { return SizePx().second; }
  std::expected<void, core::InputError> Validate() const;
  // The model's name: "pinhole", "CAHV", "CAHVOR", "CAHVORE".
  std::string_view Name() const;

  // Pixel of a point in the camera frame, with d pixel / d p_c (2x3).
  std::expected<Projection, ProjectionError> Project(const Vec3& p_c) const;
  std::expected<Vec2, ProjectionError> ProjectPoint(const Vec3& p_c) const;
  // The ray through a pixel, in the camera frame (unit direction).
  std::expected<Ray, ProjectionError> Unproject(const Vec2& pixel) const;
  // The optical centre in the model's frame (a CAHV model's C; the pinhole's origin; a
  // CAHVORE's C, where its entrance pupil sits for rays along A).
  Vec3 Center() const;
  // The camera's axes in the model's frame, as rows: x right, y down, z forward (a CAHV
  // model's H', V' and A, seed 001 eq. 9; the pinhole's identity).
  Mat3 Axes() const;
  // Focal length in pixels at the principal point: the mean of the two axes' (fx, fy; a
  // CAHV model's Hs, Vs).
  double FocalPx() const;
  // Inside the image (pixel centres run from 0 to width - 1), margin_px from its border.
  bool InImage(const Vec2& pixel, double margin_px = 0.0) const;

  // The same camera on an image scaled by `factor` about pixel 0 (x' = factor x): a
  // pyramid level is ScaledImage(2^-l) (core/image_pyramid.hpp). Distortion is unchanged.
  Camera ScaledImage(double factor) const;

  const Model& model() const { return model_; }
  template <typename T>
  const T* As() const {
    return std::get_if<T>(&model_);
  }

 private:
  std::pair<int, int> SizePx() const;
  Model model_;
};

}  // namespace homing::core
