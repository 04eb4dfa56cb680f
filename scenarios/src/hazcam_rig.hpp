#pragma once
// The rover's body-fixed hazcam pair (private to scenarios/): the pinhole model, the two
// cameras' poses in the rover frame, the pair rendered from the true rover pose, and the
// stereo frame VO takes (the cameras placed in the rover frame: fixed on the body, so a
// stop's pair needs no mast angles).
#include <cstdint>
#include <utility>

#include <opencv2/core.hpp>

#include "homing/core/pinhole_camera.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/rover.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/rover_world.hpp"
#include "homing/tracker/vo/stereo_frame.hpp"

namespace homing::scenarios {

class HazcamRig {
 public:
  // The exposure and read noise are the navcams' (the same scene, the same sensor).
  HazcamRig(const HazcamConfig& c, const NavcamConfig& sensor);

  const core::PinholeCamera& pinhole() const { return pinhole_; }
  // The camera (0 left, 1 right) in the rover frame.
  const core::SE3& rMc(int side) const { return side == 0 ? rMl_ : rMr_; }
  // Grey CV_32F in [0, 1] of full scale, from the true rover pose.
  std::pair<cv::Mat, cv::Mat> Render(const sim::Renderer& renderer, const sim::RoverWorld& world,
                                     const sim::Lighting& lighting, const core::SE3& sMr_true, std::uint64_t seed,
                                     std::uint64_t frame, sim::RenderOutput& buffers) const;
  tracker::vo::StereoFrame Frame(const cv::Mat& left, const cv::Mat& right) const;

 private:
  NavcamConfig sensor_;
  core::PinholeCamera pinhole_;
  core::SE3 rMl_, rMr_;
};

// The rig with its renderer and reused buffers: what a run keeps to take hazcam pairs.
struct HazcamView {
  HazcamView(const HazcamConfig& c, const NavcamConfig& sensor)
      : rig(c, sensor), renderer(core::Camera(rig.pinhole()), {.supersampling = sensor.supersampling}) {}
  HazcamRig rig;
  sim::Renderer renderer;
  sim::RenderOutput buffers;
};

}  // namespace homing::scenarios
