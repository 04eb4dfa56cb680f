#include "hazcam_rig.hpp"

#include <cmath>

#include "homing/core/look_at.hpp"
#include "homing/core/types.hpp"
#include "homing/sim/sensor.hpp"

namespace homing::scenarios {

HazcamRig::HazcamRig(const HazcamConfig& c, const NavcamConfig& sensor) : sensor_(sensor) {
  pinhole_.width_px = c.width_px, pinhole_.height_px = c.height_px;
  pinhole_.fx = pinhole_.fy = 0.5 * c.width_px / std::tan(0.5 * c.hfov_deg * core::kDeg);
  pinhole_.cx = (c.width_px - 1) / 2.0, pinhole_.cy = (c.height_px - 1) / 2.0;
  // The rover frame's x ahead, y left, z up: the left camera at +B/2.
  const core::Vec3 ahead(std::cos(c.tilt_deg * core::kDeg), 0.0, -std::sin(c.tilt_deg * core::kDeg));
  auto mount = [&](double y_m) {
    const core::Vec3 eye(c.forward_m, y_m, c.height_m);
    return core::LookAt(eye, eye + ahead, core::Vec3(0, 0, 1));
  };
  rMl_ = mount(0.5 * c.baseline_m), rMr_ = mount(-0.5 * c.baseline_m);
}

std::pair<cv::Mat, cv::Mat> HazcamRig::Render(const sim::Renderer& renderer, const sim::RoverWorld& world,
                                              const sim::Lighting& lighting, const core::SE3& sMr_true,
                                              std::uint64_t seed, std::uint64_t frame,
                                              sim::RenderOutput& buffers) const {
  sim::SensorModel sensor;
  sensor.seed = seed ^ 0x4a7ca3;  // its own noise, apart from the navcams'
  sensor.read_noise_electrons = sensor_.read_noise_electrons;
  sensor.electrons_per_radiance = sensor_.electrons_per_radiance;
  cv::Mat out[2];
  for (int side = 0; side < 2; ++side) {
    sensor.frame_index = 2 * frame + side;
    renderer.Render(world.scene(), sMr_true * rMc(side), lighting, sensor, buffers);
    buffers.image.convertTo(out[side], CV_32F, 1.0 / 255.0);
  }
  return {out[0], out[1]};
}

tracker::vo::StereoFrame HazcamRig::Frame(const cv::Mat& left, const cv::Mat& right) const {
  return {left, right, {core::Camera(pinhole_), rMl_.Inverse()}, {core::Camera(pinhole_), rMr_.Inverse()}};
}

}  // namespace homing::scenarios
