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
  // image's direction of the pair is the roll. Through a linear (CAHV) model the pair lies
  // along the old image's rows; through a lens's distortion it need not, so the old image's
  // own direction of it is taken off (zero for the seed's models).
  const core::Vec3 adjacent = p_s + k_m * core::Vec3(old_cam.Axes().row(0).transpose());
  const auto a = new_cam.Project(p_s), b = new_cam.Project(adjacent);
  const auto a0 = old_cam.Project(p_s), b0 = old_cam.Project(adjacent);
  if (!a || !b) return std::unexpected(std::string("the target does not project into the new camera"));
  if (!a0 || !b0) return std::unexpected(std::string("the target does not project into the old camera"));
  const core::Vec2 d = b->pixel - a->pixel, d0 = b0->pixel - a0->pixel;
  w.roll_rad = std::remainder(std::atan2(d.y(), d.x()) - std::atan2(d0.y(), d0.x()), 2.0 * M_PI);
  return w;
}

}  // namespace homing::tracker::target
