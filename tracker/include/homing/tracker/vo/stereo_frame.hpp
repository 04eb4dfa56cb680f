#pragma once
// One stereo pair as visual odometry sees it: the two images (grey, CV_32F) and the two
// camera models placed in the rig's frame f (the rover body at that stop: a mast pair's
// models follow its pan and tilt, a hazcam pair's are fixed). Motion is estimated between
// the f frames of two pairs.
#include <opencv2/core.hpp>

#include "homing/core/placed_camera.hpp"

namespace homing::tracker::vo {

struct StereoCameras {
  core::PlacedCamera left, right;
};

struct StereoFrame {
  cv::Mat left, right;
  core::PlacedCamera left_cam, right_cam;
};

}  // namespace homing::tracker::vo
