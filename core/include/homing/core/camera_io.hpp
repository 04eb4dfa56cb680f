#pragma once
// Camera files: OpenCV calibration YAML/XML (cv::FileStorage, also ROS camera_info
// YAML), JPL's CAHV/CAHVOR/CAHVORE text format, and ViSP's camera XML
// (vpXmlParserCamera). Every reader error names the file, line and field.
#include <expected>
#include <filesystem>
#include <string>
#include <variant>

#include "homing/core/cahv_camera.hpp"
#include "homing/core/camera.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/pinhole_camera.hpp"

namespace homing::core {

// OpenCV calibration file (camera_matrix, distortion_coefficients, image_width,
// image_height), as written by OpenCV's calibration sample; or a ROS camera_info YAML.
std::expected<PinholeCamera, InputError> ReadOpenCvCalibration(const std::filesystem::path& path);
std::expected<void, std::string> WriteOpenCvCalibration(const std::filesystem::path& path, const PinholeCamera& camera);

// One of the JPL models, by which keys the file has (O and R make CAHVOR, E makes CAHVORE).
using CahvModel = std::variant<CahvCamera, CahvorCamera, CahvoreCamera>;
std::expected<CahvModel, InputError> ReadJplCameraModel(const std::filesystem::path& path);
std::expected<CahvModel, InputError> ParseJplCameraModel(std::string_view text, const std::filesystem::path& name);
std::string FormatJplCameraModel(const CahvModel& model);
std::expected<void, std::string> WriteJplCameraModel(const std::filesystem::path& path, const CahvModel& model);

// ViSP camera XML. camera_name picks a <camera> by <name> (empty: the first one);
// the model with distortion is used when present and prefer_distortion is true.
std::expected<PinholeCamera, InputError> ReadVispCameraXml(const std::filesystem::path& path,
                                                           const std::string& camera_name = "",
                                                           bool prefer_distortion = true);
// Writes both ViSP models. ViSP's distortion has only kud (= k1) and its inverse kdu,
// which is fitted here by least squares over the image. Fails if the camera has any
// other distortion term, since ViSP's perspective model cannot hold it.
std::expected<void, std::string> WriteVispCameraXml(const std::filesystem::path& path, const PinholeCamera& camera,
                                                    const std::string& camera_name = "Camera");

// Fitted ViSP kdu for a kud-only camera: x_u = x_d (1 + kdu r_d^2) in pixels.
double FitVispKdu(const PinholeCamera& camera);

// Reads whichever format the extension says: .yaml/.yml (OpenCV or ROS), .xml (ViSP
// camera XML, or OpenCV FileStorage XML), .cahv/.cahvor/.cahvore/.cmod (JPL; only a
// CAHV(OR) that converts exactly to a pinhole is accepted here).
std::expected<PinholeCamera, InputError> ReadPinholeCamera(const std::filesystem::path& path);

// Any camera file as the one camera type: a JPL model stays the CAHV, CAHVOR or CAHVORE
// model it is (in its own frame: the trackers need no pinhole); the others are pinholes.
std::expected<Camera, InputError> ReadCamera(const std::filesystem::path& path);

}  // namespace homing::core
