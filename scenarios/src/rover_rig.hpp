#pragma once
// The rover's navcam stereo rig on the pan/tilt mast (private to scenarios/): the
// cameras' intrinsics, their calibrated poses on the head, the CAHVOR models a stop
// gives the tracker (placed by the pose estimate) and the rendered pair (placed by the
// truth).
#include <expected>
#include <string>
#include <utility>

#include <opencv2/core.hpp>

#include "homing/arm/mast_pointing.hpp"
#include "homing/core/cahv_camera.hpp"
#include "homing/core/pinhole_camera.hpp"
#include "homing/scenarios/rover.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/rover_world.hpp"

namespace homing::scenarios {

// The exposure a stop was taken with, and the subframe's mean level it gave (of full scale).
struct NavcamExposure {
  double electrons_per_radiance = 0.0;  // 0: not yet set (the config's starting exposure)
  double subframe_fraction = 0.0;
  int iterations = 0;  // exposures taken at this stop to settle it
};

class NavcamRig {
 public:
  explicit NavcamRig(const NavcamConfig& c);

  const core::PinholeCamera& pinhole() const { return pinhole_; }
  const arm::MastRig& left() const { return left_; }
  // The camera (0 left, 1 right) in the site frame.
  core::SE3 sMc(const core::SE3& sMr, const arm::MastAngles& a, int side) const {
    return sMr * (side == 0 ? left_ : right_).rMc(a);
  }
  // Both CAHVOR models in the site frame.
  std::expected<std::pair<core::CahvorCamera, core::CahvorCamera>, std::string> Models(const core::SE3& sMr,
                                                                                       const arm::MastAngles& a) const;
  // The mast angles that put target_s on the left optical axis, from the rover pose sMr.
  std::expected<arm::MastAngles, std::string> Point(const core::SE3& sMr, const core::Vec3& target_s) const;
  // The pair rendered from the true rover pose, grey CV_32F in [0, 1] of full scale;
  // `buffers` is the renderer's output reused from stop to stop (a frame loop allocates
  // nothing); `exposure` carries the exposure from stop to stop (subframe control adjusts
  // it on this stop's left image before the right one is taken).
  std::pair<cv::Mat, cv::Mat> Render(const sim::Renderer& renderer, const sim::RoverWorld& world,
                                     const sim::Lighting& lighting, const core::SE3& sMr_true, const arm::MastAngles& a,
                                     std::uint64_t seed, std::uint64_t frame, sim::RenderOutput& buffers,
                                     NavcamExposure& exposure) const;

 private:
  sim::SensorModel Sensor(std::uint64_t seed) const;

  NavcamConfig config_;
  core::PinholeCamera pinhole_;
  arm::MastRig left_, right_;
};

}  // namespace homing::scenarios
