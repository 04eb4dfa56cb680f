#pragma once
// A stereo rig's extrinsics as calibration tools write them: the right camera from the left
// in OpenCV's convention, p_right = R p_left + T (metres), read from OpenCV's
// stereoCalibrate / stereoRectify FileStorage (R, T), a Kalibr camchain (cam1's
// T_cn_cnm1) or the right camera's ROS camera_info (its projection and rectification
// matrices, with the left's rectification matrix). Kalibr's camchain also gives both
// intrinsics.
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/input_error.hpp"
#include "homing/core/pinhole_camera.hpp"
#include "homing/core/types.hpp"

namespace homing::core {

struct StereoExtrinsics {
  Mat3 R = Mat3::Identity();
  Vec3 T_m = Vec3::Zero();
};

// Which of the three the file is, by its keys. left_camera: the left camera's file (the ROS
// camera_info pair needs its rectification matrix); may be empty for the other two.
std::expected<StereoExtrinsics, InputError> ReadStereoExtrinsics(const std::filesystem::path& path,
                                                                 const std::filesystem::path& left_camera = {});
// R a rotation, and a baseline |T| within [1 cm, 5 m]: outside it the file is almost surely
// in other units (OpenCV's T is in the calibration target's, often millimetres).
std::expected<void, std::string> CheckStereoExtrinsics(const StereoExtrinsics& e);
// Camera `name` (cam0, cam1) of a Kalibr camchain: the pinhole model with radtan
// (k1 k2 p1 p2) or no distortion.
std::expected<PinholeCamera, InputError> ReadKalibrCamera(const std::filesystem::path& path, const std::string& name);
// The file is a Kalibr camchain (it has cam0 with intrinsics).
bool IsKalibrCamchain(const std::filesystem::path& path);

}  // namespace homing::core
