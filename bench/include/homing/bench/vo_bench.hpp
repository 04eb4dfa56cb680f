#pragma once
// `homing bench vo`: stereo visual odometry on rendered rover traverses (a straight drive
// at the Mars-yard rock on a shallow incline, steps with slip the wheels miss), at
// 640x480 and 1024x768, one core. homing's VO (tracker/vo) against OpenCV's own pipeline
// as the peer, on the same pairs with the same calibration and the same wheel prediction:
// goodFeaturesToTrack, calcOpticalFlowPyrLK left to right (stereo) and into the next left
// image (from the predicted flow), triangulatePoints, solvePnPRansac. Each side's time
// is its whole update (detection, stereo, tracking, motion); drift is the final position
// error over the distance travelled; a failed step falls back to the prediction for both.
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

struct VoBenchOptions {
  int traverses = 5;  // independent paths per image size (the first: the fixed pattern)
  int stops = 12;     // pairs per traverse
  double step_m = 0.45;
  double slip = 0.3;  // fraction of each commanded step lost
  int repeats = 5;    // each update timed as the least of this many runs
};

std::expected<std::string, core::Error> RunVoBench(const std::filesystem::path& out_dir,
                                                   const VoBenchOptions& options = {});

}  // namespace homing::bench
