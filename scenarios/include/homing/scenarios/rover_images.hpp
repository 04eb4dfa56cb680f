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
#include "homing/core/se3.hpp"
#include "homing/scenarios/rover_campaign.hpp"

namespace homing::scenarios {

struct RoverImagesConfig {
  std::string name = "rover_images";
  std::string left, right;  // printf patterns (left/%04d.png) or folders (their images in name order)
  int first_pair = 0;       // the first index of a pattern
  int max_pairs = 100000;
  std::filesystem::path left_camera, right_camera;
  // For pinhole files: the right camera from the left (OpenCV's stereoCalibrate R, T:
  // p_right = R p_left + T) and the left camera's mount (level, facing the rover's x).
  core::Mat3 right_R = core::Mat3::Identity();
  core::Vec3 right_T_m = core::Vec3(-0.2, 0.0, 0.0);
  double mount_height_m = 1.5, mount_tilt_deg = 0.0;
  std::filesystem::path odometry;  // optional CSV: dx_m,dy_m,dz_m,droll_deg,dpitch_deg,dyaw_deg per step
  // Without odometry every move is unseen: loss criteria 3 and 4 then allow max_step_m
  // per pair at 100 % slip (seed 001 4.6's slip term).
  double max_step_m = 1.0;
  core::Vec2 designated_px = core::Vec2::Zero();
  std::vector<RoverTrackerConfig> trackers;  // empty: flown

  std::expected<void, std::string> Validate() const;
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
  std::string final_state;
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
