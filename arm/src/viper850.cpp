#include "homing/arm/viper850.hpp"

#include <numbers>

#include "homing/core/so3.hpp"

namespace homing::arm {
namespace {
constexpr double kPi = std::numbers::pi;
using core::kDeg;
}  // namespace

SerialChain Viper850(const core::SE3& eMc, double velocity_scale) {
  SerialChain c;
  c.name = "viper850";
  c.convention = DhConvention::kStandard;
  // d6: the 0.080 m flange plus the 0.1016 m tool changer, as vpViper850 has it.
  const double a1 = 0.075, d1 = 0.335, a2 = 0.365, a3 = 0.090, d4 = 0.405, d6 = 0.080 + 0.1016;
  // (theta offset, d, a, alpha); derived from vpViper::get_fMe, checked against it in the oracle test.
  c.joints = {
      {0.0, d1, a1, -kPi / 2, -170 * kDeg, 170 * kDeg, 250 * kDeg},
      {0.0, 0.0, a2, 0.0, -190 * kDeg, 45 * kDeg, 250 * kDeg},
      {0.0, 0.0, -a3, kPi / 2, -29 * kDeg, 256 * kDeg, 250 * kDeg},
      {0.0, d4, 0.0, -kPi / 2, -190 * kDeg, 190 * kDeg, 375 * kDeg},
      {0.0, 0.0, 0.0, kPi / 2, -120 * kDeg, 120 * kDeg, 375 * kDeg},
      {0.0, d6, 0.0, 0.0, -360 * kDeg, 360 * kDeg, 600 * kDeg},
  };
  for (auto& j : c.joints) j.max_velocity_rad_s *= velocity_scale;
  c.eMt = eMc;
  return c;
}

SerialChain Viper850OnRail(double rail_length_m, const core::SE3& eMc, double velocity_scale) {
  SerialChain c = Viper850(eMc, velocity_scale);
  c.name = "viper850_on_rail";
  DhJoint rail{0.0, 0.0, 0.0, -kPi / 2, 0.0, rail_length_m, 0.25 * velocity_scale, true};
  c.joints.insert(c.joints.begin(), rail);
  return c;
}

SerialChain PanTiltMast(double mast_height_m, double camera_offset_m) {
  SerialChain c;
  c.name = "pan_tilt_mast";
  c.convention = DhConvention::kStandard;
  // Pan about base z at the mast top; tilt about the (rotated) horizontal y axis; then
  // the camera frame (z forward along the base's +x at zero, x right, y down).
  c.joints = {
      {0.0, mast_height_m, 0.0, -kPi / 2, -kPi, kPi, 1.0},
      {0.0, 0.0, camera_offset_m, 0.0, -kPi / 2, kPi / 2, 1.0},
  };
  // Frame 2 at zero: x = base x, y = -base z, z = base y. Camera: z_c = x_2, x_c = -z_2, y_c = y_2.
  core::Mat3 R;
  R.col(0) = core::Vec3(0, 0, -1);
  R.col(1) = core::Vec3(0, 1, 0);
  R.col(2) = core::Vec3(1, 0, 0);
  c.eMt = core::SE3(R, core::Vec3::Zero());
  return c;
}

}  // namespace homing::arm
