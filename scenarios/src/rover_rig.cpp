#include "rover_rig.hpp"

#include "homing/arm/viper850.hpp"
#include "homing/core/camera_conversion.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"

namespace homing::scenarios {

NavcamRig::NavcamRig(const NavcamConfig& c) : config_(c) {
  pinhole_.width_px = c.width_px, pinhole_.height_px = c.height_px;
  pinhole_.fx = pinhole_.fy = c.FocalPx();
  pinhole_.cx = (c.width_px - 1) / 2.0, pinhole_.cy = (c.height_px - 1) / 2.0;
  pinhole_.distortion.k1 = c.radial_k1;
  const arm::SerialChain chain = arm::PanTiltMast(c.mast_height_m, c.head_offset_m);
  // Small, known misalignments of each camera on the head (calibration), in opposite
  // senses; the tool frame's x is right, so the left camera sits at -B/2.
  const double m = c.misalignment_deg * core::kDeg;
  left_ = {chain, core::SE3(core::ExpSO3(core::Vec3(0.6 * m, -0.8 * m, 0.3 * m)), core::Vec3(-c.baseline_m / 2, 0, 0))};
  right_ = {chain,
            core::SE3(core::ExpSO3(core::Vec3(-0.5 * m, 0.7 * m, -0.2 * m)), core::Vec3(c.baseline_m / 2, 0, 0))};
}

std::expected<std::pair<core::CahvorCamera, core::CahvorCamera>, std::string> NavcamRig::Models(
    const core::SE3& sMr, const arm::MastAngles& a) const {
  auto l = core::PinholeToCahvor(pinhole_, sMc(sMr, a, 0));
  auto r = core::PinholeToCahvor(pinhole_, sMc(sMr, a, 1));
  if (!l || !r) return std::unexpected(l ? r.error() : l.error());
  return std::pair{std::move(*l), std::move(*r)};
}

std::expected<arm::MastAngles, std::string> NavcamRig::Point(const core::SE3& sMr, const core::Vec3& target_s) const {
  return arm::PointMastPrecise(left_, sMr.Inverse() * target_s, config_.mast_height_m);
}

std::pair<cv::Mat, cv::Mat> NavcamRig::Render(const sim::Renderer& renderer, const sim::RoverWorld& world,
                                              const sim::Lighting& lighting, const core::SE3& sMr_true,
                                              const arm::MastAngles& a, std::uint64_t seed, std::uint64_t frame,
                                              sim::RenderOutput& buffers) const {
  sim::SensorModel sensor;
  sensor.seed = seed;
  sensor.read_noise_electrons = config_.read_noise_electrons;
  sensor.electrons_per_radiance = 80000.0;  // exposure for a dark (albedo 0.25) sunlit terrain
  cv::Mat out[2];
  for (int side = 0; side < 2; ++side) {
    sensor.frame_index = 2 * frame + side;
    renderer.Render(world.scene(), sMc(sMr_true, a, side), lighting, sensor, buffers);
    buffers.image.convertTo(out[side], CV_32F, 1.0 / 255.0);
  }
  return {out[0], out[1]};
}

}  // namespace homing::scenarios
