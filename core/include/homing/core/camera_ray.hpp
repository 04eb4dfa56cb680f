#pragma once
// What a camera model returns: a projection outcome and a back-projected ray.
#include <expected>
#include <string_view>

#include "homing/core/types.hpp"

namespace homing::core {

// Why a 3D point has no image. These are normal outcomes (a target behind the camera,
// outside a fisheye's domain), so projection returns std::expected rather than throwing.
enum class ProjectionError {
  kBehindCamera,   // the point is on or behind the camera's image plane
  kOutsideDomain,  // the lens model is not defined there (e.g. past a fisheye's 90 deg)
  kNoConvergence,  // an iterative model failed to converge (reported, never silent)
  kNotFinite,      // the input had a NaN or an infinity
};
std::string_view ToString(ProjectionError e);

// A pixel, optionally with its Jacobian d(pixel)/d(point) (2x3).
struct Projection {
  Vec2 pixel;
  Mat23 J_pixel_point;
};

// A ray: origin plus unit direction, in the model's frame. Central models have the
// origin at the projection centre; CAHVORE's origin moves along O with the angle.
struct Ray {
  Vec3 origin;
  Vec3 direction;
  Vec3 At(double s) const { return origin + s * direction; }
};

}  // namespace homing::core
