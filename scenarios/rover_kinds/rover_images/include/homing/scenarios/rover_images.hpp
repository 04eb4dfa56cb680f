#pragma once
// A user's own stereo pairs through the rover target trackers (`kind: rover_images`):
// left and right images (printf patterns or folders, any bit depth: 8- or 16-bit, float;
// colour is turned grey), a stereo calibration (two JPL CAHV/CAHVOR files in the rover
// frame, or two pinhole files of any format homing reads (OpenCV or ROS YAML, ViSP XML)
// with the right camera's pose from OpenCV's stereo convention p_right = R p_left + T, the
// left camera mounted level at a height), optional odometry (the rover's pose change
// from each pair to the next), and a designated pixel in the first left image. Each
// configuration designates the pixel by point stereo and tracks it through the pairs:
// with the odometry the prediction follows the pose change; without it the rover is taken
// to stand still and the search window finds the target around its last position.
#include <expected>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/rover.hpp"
#include "homing/scenarios/stereo_sequence.hpp"

namespace homing::scenarios {

struct RoverImagesConfig : StereoSequenceSpec {  // the pairs, calibration and odometry
  std::string name = "rover_images";
  // Without odometry every move is unseen: loss criteria 3 and 4 then allow max_step_m
  // per pair at 100 % slip (seed 001 4.6's slip term).
  double max_step_m = 1.0;
  core::Vec2 designated_px = core::Vec2::Zero();
  // The designation's stereo search spans these ranges (the rig's baseline and focal
  // length turn them into disparities); a point outside them is refused.
  double min_range_m = 1.0, max_range_m = 100.0;
  // The trackers' pixel sizes (template, search window, pyramid depth, stereo span) are
  // seed 001's for its navcam and grow with a longer focal length (ScaledToFocal).
  bool scale_to_focal = true;
  std::vector<RoverTrackerConfig> trackers;  // empty: flown

  std::expected<void, core::InputError> Validate() const;
};

// One pair as a configuration saw it.
struct RoverImagesStep {
  int pair = 0;
  std::filesystem::path left_file;
  FrameRecord record;
  tracker::target::VisualTargetUpdate update;
};

struct RoverImagesTrack {
  std::string tracker;
  std::string designation_error;  // why the designation failed ("" when it did not)
  core::Vec3 designated_p_s = core::Vec3::Zero();
  int updates = 0, found = 0;
  core::TrackerState final_state = core::TrackerState::kNormal;
  std::vector<RoverImagesStep> steps;
  cv::Mat final_left, subframe_strip;
};

struct RoverImagesRun {
  RoverImagesConfig config;
  int pairs = 0;
  bool odometry = false;
  cv::Mat first_left;
  std::vector<RoverImagesTrack> tracks;
};

std::expected<RoverImagesRun, core::Error> RunRoverImages(const RoverImagesConfig& config);
std::string RoverImagesSummaryJson(const RoverImagesRun& run);
// summary.json, stops.csv (every pair of every configuration: 2-D, right pixel, the
// target's 3-D point in the site (first pair's rover) frame and in the camera, sigma,
// scores, scale, roll, state, loss), designation.png, final_<tracker>.png and
// subframes_<tracker>.png, each atomically.
std::expected<void, std::string> WriteRoverImagesOutputs(const RoverImagesRun& run,
                                                         const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
