#pragma once
// A user's stereo sequence as the rover kinds read it (`kind: rover_images`, `kind:
// vo_images`): left and right images (printf patterns or folders, any bit depth: 8- or
// 16-bit, float; colour turned grey), a stereo calibration (two JPL CAHV/CAHVOR/CAHVORE
// files in the rover frame, or two pinhole files of any format homing reads, or a Kalibr
// camchain, with the right camera's pose from OpenCV's stereo convention p_right = R
// p_left + T, inline or from an extrinsics file, the left camera mounted at a height and
// tilt), and optional odometry (the rover's pose change from each pair to the next:
// dx_m,dy_m,dz_m,droll_deg,dpitch_deg,dyaw_deg). Each model is used as it is: nothing is
// converted to CAHVOR.
#include <expected>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/error.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/placed_camera.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

struct StereoSequence;

struct StereoSequenceSpec {
  std::string left, right;  // printf patterns (left/%04d.png) or folders (their images in name order)
  int first_pair = 0;       // the first index of a pattern
  int max_pairs = 100000;
  std::filesystem::path left_camera, right_camera;
  // For pinhole files: the right camera from the left (OpenCV's stereoCalibrate R, T:
  // p_right = R p_left + T), inline or from `extrinsics` (core/stereo_extrinsics.hpp), and
  // the left camera's mount (facing the rover's x, tilted down by mount_tilt_deg).
  core::Mat3 right_R = core::Mat3::Identity();
  core::Vec3 right_T_m = core::Vec3(-0.2, 0.0, 0.0);
  std::filesystem::path extrinsics;
  double mount_height_m = 1.5, mount_tilt_deg = 0.0;
  std::filesystem::path odometry;  // optional CSV, one row per step (pairs - 1)
  // The listing, calibration and odometry as the scenario's check opened them (the run
  // uses them; the images are read again pair by pair); empty: opened at run time.
  std::shared_ptr<const StereoSequence> opened;
};

struct StereoSequence {
  std::vector<std::filesystem::path> left, right;
  std::vector<core::SE3> sMr;          // the rover at each pair by the odometry (identity without it)
  core::PlacedCamera left_r, right_r;  // any of core's models, placed in the rover frame
  bool odometry = false;
};

// Lists the images and reads the calibration and odometry; every problem an exit-3 error
// naming the file (and line) and the spec's field that holds it (calibration.left, ...).
std::expected<StereoSequence, core::Error> OpenStereoSequence(const StereoSequenceSpec& spec);
// The check's opened sequence where there is one, else OpenStereoSequence.
std::expected<StereoSequence, core::Error> OpenedStereoSequence(const StereoSequenceSpec& spec);
// Pair k, grey CV_32F in [0, 1] of its type's range; the calibration's size is required.
std::expected<std::pair<cv::Mat, cv::Mat>, core::Error> ReadStereoPair(const StereoSequence& s, std::size_t k);
// Kind::check_files of the stereo-pair kinds: the calibration opens and every pair reads
// at its size (the first five problems, then a count), at the scenario's `left` field.
std::vector<core::InputError> CheckStereoFiles(const YamlFields& root, StereoSequenceSpec& spec);

}  // namespace homing::scenarios
