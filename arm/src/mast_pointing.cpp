#include "homing/arm/mast_pointing.hpp"

#include <fmt/format.h>

#include <cmath>

namespace homing::arm {
namespace {

// The target's direction off the camera's optical axis: (x/z, y/z) in the camera frame.
std::expected<core::Vec2, std::string> OffAxis(const MastRig& rig, const MastAngles& a, const core::Vec3& target_r) {
  const core::Vec3 p_c = rig.rMc(a).Inverse() * target_r;
  if (!(p_c.z() > 1e-6)) return std::unexpected(std::string("the target is behind the camera"));
  return core::Vec2(p_c.x() / p_c.z(), p_c.y() / p_c.z());
}

}  // namespace

MastAngles PointMastSimple(const core::Vec3& target_r, double mast_height_m) {
  return {std::atan2(target_r.y(), target_r.x()), std::atan2(mast_height_m - target_r.z(), target_r.head<2>().norm())};
}

std::expected<MastAngles, std::string> PointMastPrecise(const MastRig& rig, const core::Vec3& target_r,
                                                        double mast_height_m) {
  MastAngles a = PointMastSimple(target_r, mast_height_m);
  for (int it = 0; it < 30; ++it) {
    const auto e = OffAxis(rig, a, target_r);
    if (!e) return std::unexpected(e.error());
    if (e->norm() < 1e-12) break;
    Eigen::Matrix2d J;
    constexpr double h = 1e-7;
    for (int k = 0; k < 2; ++k) {
      MastAngles b = a;
      (k == 0 ? b.pan_rad : b.tilt_rad) += h;
      const auto eb = OffAxis(rig, b, target_r);
      if (!eb) return std::unexpected(eb.error());
      J.col(k) = (*eb - *e) / h;
    }
    if (std::abs(J.determinant()) < 1e-12)
      return std::unexpected(std::string("mast pointing: singular (target on the pan axis?)"));
    const Eigen::Vector2d step = J.colPivHouseholderQr().solve(-*e);
    a.pan_rad += step.x(), a.tilt_rad += step.y();
    if (it == 29) return std::unexpected(std::string("mast pointing did not converge"));
  }
  const auto off = OffAxis(rig, a, target_r);
  if (!off || off->norm() > 1e-9) return std::unexpected(std::string("mast pointing did not converge"));
  if (!rig.chain.JointsOutsideLimits(a.q()).empty()) {
    return std::unexpected(
        fmt::format("mast pointing: pan {:.3f} / tilt {:.3f} rad outside the joint limits", a.pan_rad, a.tilt_rad));
  }
  return a;
}

}  // namespace homing::arm
