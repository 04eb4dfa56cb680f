#include "homing/core/placed_camera.hpp"

namespace homing::core {

std::expected<Projection, ProjectionError> PlacedCamera::Project(const Vec3& p_f) const {
  auto p = model.Project(cMf * p_f);
  if (p) p->J_pixel_point = p->J_pixel_point * cMf.rotation();
  return p;
}

std::expected<Ray, ProjectionError> PlacedCamera::Unproject(const Vec2& pixel) const {
  auto ray = model.Unproject(pixel);
  if (!ray) return ray;
  const SE3 fMc = cMf.Inverse();
  return Ray{fMc * ray->origin, fMc.rotation() * ray->direction};
}

}  // namespace homing::core
