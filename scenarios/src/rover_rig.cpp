#include "rover_rig.hpp"

#include "homing/arm/viper850.hpp"
#include "homing/core/camera_conversion.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"
#include "homing/sim/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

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

namespace {

double FullScaleDn(const NavcamConfig& c) { return c.bit_depth == 12 ? 4095.0 : 255.0; }

// The subframe's mean level, of full scale.
double SubframeFraction(const cv::Mat& image, int side_px, double full_scale_dn) {
  const int w = std::min(side_px, image.cols), h = std::min(side_px, image.rows);
  const cv::Rect r((image.cols - w) / 2, (image.rows - h) / 2, w, h);
  return cv::mean(image(r))[0] / full_scale_dn;
}

}  // namespace

sim::SensorModel NavcamRig::Sensor(std::uint64_t seed) const {
  sim::SensorModel sensor;
  sensor.seed = seed;
  sensor.read_noise_electrons = config_.read_noise_electrons;
  if (config_.bit_depth == 12) {
    sensor.format = sim::PixelFormat::kU16;
    sensor.gain_dn_per_electron = 4095.0 / sensor.full_well_electrons;  // the full well at 4095 DN
  }
  return sensor;
}

std::pair<cv::Mat, cv::Mat> NavcamRig::Render(const sim::Renderer& renderer, const sim::RoverWorld& world,
                                              const sim::Lighting& lighting, const core::SE3& sMr_true,
                                              const arm::MastAngles& a, std::uint64_t seed, std::uint64_t frame,
                                              sim::RenderOutput& buffers, NavcamExposure& exposure) const {
  sim::SensorModel sensor = Sensor(seed);
  if (exposure.electrons_per_radiance <= 0.0) exposure.electrons_per_radiance = config_.electrons_per_radiance;
  sensor.electrons_per_radiance = exposure.electrons_per_radiance;
  const double full_scale = FullScaleDn(config_);
  cv::Mat out[2];
  sensor.frame_index = 2 * frame;
  renderer.Render(world.scene(), sMc(sMr_true, a, 0), lighting, sensor, buffers);
  exposure.iterations = 1;
  exposure.subframe_fraction = SubframeFraction(buffers.image, config_.exposure_subframe_px, full_scale);
  // Seed 001 4.5: expose for the subframe around the target, not the whole image. Each
  // retry re-exposes the same scene (the rover stands still at a stop), up to 4 exposures.
  while (config_.subframe_exposure && exposure.iterations < 4) {
    const double ratio = config_.exposure_target_fraction / std::max(exposure.subframe_fraction, 1e-3);
    if (std::abs(ratio - 1.0) < 0.1) break;
    exposure.electrons_per_radiance *= std::clamp(ratio, 0.25, 4.0);
    sensor.electrons_per_radiance = exposure.electrons_per_radiance;
    sim::ApplySensor(buffers.radiance, sensor, buffers.image);
    exposure.subframe_fraction = SubframeFraction(buffers.image, config_.exposure_subframe_px, full_scale);
    ++exposure.iterations;
  }
  buffers.image.convertTo(out[0], CV_32F, 1.0 / full_scale);
  sensor.frame_index = 2 * frame + 1;
  renderer.Render(world.scene(), sMc(sMr_true, a, 1), lighting, sensor, buffers);
  buffers.image.convertTo(out[1], CV_32F, 1.0 / full_scale);
  return {out[0], out[1]};
}

}  // namespace homing::scenarios
