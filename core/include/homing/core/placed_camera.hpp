#pragma once
// A camera model placed in a rig's frame f (a rover body, a stereo head): it projects and
// back-projects points given in f, so the two cameras of a stereo pair (or one camera at
// two stops) share one frame whatever their models' own frames are. A CAHV-family model
// already given in f has cMf = identity.
#include <expected>

#include "homing/core/camera.hpp"
#include "homing/core/se3.hpp"

namespace homing::core {

struct PlacedCamera {
  Camera model;
  SE3 cMf = SE3::Identity();  // f to the model's own frame

  // Pixel of p_f, with d pixel / d p_f (2x3).
  std::expected<Projection, ProjectionError> Project(const Vec3& p_f) const;
  // The pixel's ray in f.
  std::expected<Ray, ProjectionError> Unproject(const Vec2& pixel) const;
  // The optical centre in f, and the camera's axes (x right, y down, z forward) as rows in f.
  Vec3 Center() const { return cMf.Inverse() * model.Center(); }
  Mat3 Axes() const { return model.Axes() * cMf.rotation(); }
  // p_f in the camera's own axes about its centre (x right, y down, z forward).
  Vec3 InCamera(const Vec3& p_f) const { return Axes() * (p_f - Center()); }
  // The camera moved by fMg: the same camera with points given in frame g.
  PlacedCamera InFrame(const SE3& fMg) const { return {model, cMf * fMg}; }
};

}  // namespace homing::core
