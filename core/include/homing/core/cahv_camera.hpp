#pragma once
// JPL's CAHV family of camera models (Yakimovsky & Cunningham; Gennery 2001, 2006):
// C is the projection centre, A the unit optical axis, H and V the horizontal and
// vertical information vectors (not necessarily orthogonal), all in one reference
// frame (for a rover, usually the rover or site frame). A point P projects to
//   x = (P - C).H / (P - C).A,   y = (P - C).V / (P - C).A        (CAHV)
// CAHVOR adds radial distortion about the optical axis O with coefficients R;
// CAHVORE adds a moving entrance pupil E for wide-angle and fisheye lenses.
#include <expected>
#include <string>

#include "homing/core/camera_ray.hpp"
#include "homing/core/input_error.hpp"

namespace homing::core {

struct CahvCamera {
  int width_px = 0;
  int height_px = 0;
  Vec3 C = Vec3::Zero();
  Vec3 A = Vec3::UnitZ();
  Vec3 H = Vec3(500.0, 0.0, 319.5);
  Vec3 V = Vec3(0.0, 500.0, 239.5);

  std::expected<void, core::InputError> Validate() const;

  std::expected<Projection, ProjectionError> Project(const Vec3& p) const;
  std::expected<Ray, ProjectionError> Unproject(const Vec2& pixel) const;

  // Derived quantities (Gennery): hc = A.H, vc = A.V, hs = |A x H|, vs = |A x V|, and
  // the unit image axes H' = (H - hc A)/hs and V' = (V - vc A)/vs. Seed 001 eqs. 7-9
  // use H' (called H_x there) to define zero template roll.
  double Hc() const { return A.dot(H); }
  double Vc() const { return A.dot(V); }
  double Hs() const { return A.cross(H).norm(); }
  double Vs() const { return A.cross(V).norm(); }
  Vec3 HorizontalAxis() const { return (H - Hc() * A) / Hs(); }  // seed 001 eq. 9
  Vec3 VerticalAxis() const { return (V - Vc() * A) / Vs(); }
};

struct CahvorCamera {
  CahvCamera cahv;
  Vec3 O = Vec3::UnitZ();  // optical axis of the radial distortion (unit)
  Vec3 R = Vec3::Zero();   // radial distortion r0, r1, r2

  std::expected<void, core::InputError> Validate() const;
  std::expected<Projection, ProjectionError> Project(const Vec3& p) const;
  std::expected<Ray, ProjectionError> Unproject(const Vec2& pixel) const;
};

struct CahvoreCamera {
  CahvorCamera cahvor;
  Vec3 E = Vec3::Zero();  // entrance-pupil terms e0, e1, e2
  // Gennery's model type: 1 perspective (linearity 1), 2 fisheye (linearity 0),
  // 3 general (linearity given).
  double linearity = 1.0;

  std::expected<void, core::InputError> Validate() const;
  std::expected<Projection, ProjectionError> Project(const Vec3& p) const;
  std::expected<Ray, ProjectionError> Unproject(const Vec2& pixel) const;
};

// Linearity of a CAHVORE model type (T) and parameter (P) as JPL files store them.
std::expected<double, std::string> CahvoreLinearity(int model_type, double parameter);

}  // namespace homing::core
