#include "homing/tracker/target/template_warp.hpp"

#include <cmath>

namespace homing::tracker::target {

std::expected<TemplateWarpPrediction, std::string> PredictTemplateWarp(const core::PlacedCamera& old_cam,
                                                                       const core::PlacedCamera& new_cam,
                                                                       const core::Vec3& p_s, double k_m) {
  TemplateWarpPrediction w;
  const double d_old = (p_s - old_cam.Center()).norm(), d_new = (p_s - new_cam.Center()).norm();
  if (!(d_new > 1e-9)) return std::unexpected(std::string("the target is at the new camera's centre"));
  w.scale = d_old / d_new;  // seed 001 eq. 6
  // Eqs. 7-10: a point k_m along the old camera's horizontal image axis H_x; the new
  // image's direction of the pair is the roll.
  const core::Vec3 adjacent = p_s + k_m * core::Vec3(old_cam.Axes().row(0).transpose());
  const auto a = new_cam.Project(p_s), b = new_cam.Project(adjacent);
  if (!a || !b) return std::unexpected(std::string("the target does not project into the new camera"));
  const core::Vec2 d = b->pixel - a->pixel;
  w.roll_rad = std::atan2(d.y(), d.x());
  return w;
}

}  // namespace homing::tracker::target
