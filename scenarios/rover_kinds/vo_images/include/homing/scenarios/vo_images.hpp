#pragma once
// A user's own stereo sequence through visual odometry (`kind: vo_images`): the
// pairs, calibration and optional wheel odometry of stereo_sequence.hpp; each pair's
// motion from the last by tracker/vo, seeded by the odometry (without it, by standing
// still: the tracking window must then hold the motion), falling back to the odometry on a
// failed step. The trajectory is the rover's pose at each pair in the first pair's rover
// frame, written as CSV and in the TUM format (`t tx ty tz qx qy qz qw`) that standard
// evaluation tools read.
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "homing/core/error.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/stereo_sequence.hpp"
#include "homing/tracker/vo/visual_odometry.hpp"

namespace homing::scenarios {

struct VoImagesConfig : StereoSequenceSpec {
  std::string name = "vo_images";
  tracker::vo::VoParams vo;
  std::filesystem::path timestamps;  // optional: one time (s) per pair, one per line; else the pair index
};

struct VoImagesStep {
  int pair = 0;
  std::filesystem::path left_file;
  double t_s = 0.0;
  core::SE3 sMr;                 // VO's (the odometry's on a failed step), first pair's rover frame
  core::SE3 sMr_odometry;        // the odometry's alone
  tracker::vo::VoUpdate update;  // its motion, covariance, counts (next keyframe dropped)
  double ms = 0.0;
};

struct VoImagesRun {
  VoImagesConfig config;
  int pairs = 0;
  bool odometry = false;
  std::vector<VoImagesStep> steps;  // one per pair (the first: identity, no update)
};

std::expected<VoImagesRun, core::Error> RunVoImages(const VoImagesConfig& config);
std::string VoImagesSummaryJson(const VoImagesRun& run);
// summary.json, trajectory.csv, trajectory.tum and (with odometry) odometry.tum, atomically.
std::expected<void, std::string> WriteVoImagesOutputs(const VoImagesRun& run, const std::filesystem::path& out_dir);

}  // namespace homing::scenarios
