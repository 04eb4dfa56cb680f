#pragma once
// OpenCV FileStorage for the calibration readers (camera_io.cpp, stereo_extrinsics.cpp):
// OpenCV YAML/XML, ROS camera_info and Kalibr YAML opened alike, and their matrices read
// in any of the three layouts. Internal to core/.
#include <expected>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

#include "homing/core/input_error.hpp"

namespace homing::core::camera_text {

// A matrix node: OpenCV's !!opencv-matrix, ROS's {rows, cols, data}, a flat sequence (one
// row) or a sequence of rows (Kalibr's 4x4); CV_64F.
std::expected<cv::Mat, std::string> ReadMatrixNode(const cv::FileNode& node);
// Opens an OpenCV / ROS / Kalibr calibration file (YAML or XML) as a FileStorage.
std::expected<void, InputError> OpenCameraStorage(const std::filesystem::path& path, cv::FileStorage& fs);

}  // namespace homing::core::camera_text
