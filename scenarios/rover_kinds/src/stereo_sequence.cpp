#include "homing/scenarios/stereo_sequence.hpp"
#include "homing/core/atomic_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "homing/core/camera_conversion.hpp"
#include "homing/core/camera_io.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/stereo_extrinsics.hpp"
#include "homing/core/types.hpp"
#include "homing/scenarios/image_files.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec3;

// An error of a file a spec field names, at that field (CheckStereoFiles places it in the
// scenario file).
core::Error AtSpecField(std::string field, std::string message) {
  return core::Error::BadInput(core::FieldError(std::move(field), std::move(message)));
}

std::expected<std::vector<std::filesystem::path>, std::string> ListImages(const std::string& spec, int first,
                                                                          int max_files) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  if (IsPattern(spec)) {
    for (int k = first; static_cast<int>(files.size()) < max_files; ++k) {
      const std::string f = FrameFile(spec, k);
      if (f.empty()) return std::unexpected(fmt::format("'{}' is not a printf pattern like l%04d.png", spec));
      if (!std::filesystem::exists(f, ec)) break;
      files.emplace_back(f);
    }
  } else if (std::filesystem::is_directory(spec, ec)) {
    files = FilesInNameOrder(spec, IsImageFile);
    if (static_cast<int>(files.size()) > max_files) files.resize(static_cast<std::size_t>(max_files));
  } else {
    return std::unexpected(fmt::format("'{}' is neither a printf pattern nor a folder", spec));
  }
  if (files.empty()) return std::unexpected(fmt::format("no images in '{}'", spec));
  return files;
}

// Any bit depth and channel count as grey CV_32F in [0, 1] of the type's range (NCC does
// not mind the gain, so a 12-bit image stored in 16 bits needs no rescaling).
std::expected<cv::Mat, std::string> ReadGrey(const std::filesystem::path& path, int width_px, int height_px) {
  auto read = ReadImage(path);
  if (!read) return std::unexpected(read.error());
  cv::Mat raw = *read, grey, out;
  if (raw.channels() == 3 || raw.channels() == 4)
    cv::cvtColor(raw, grey, raw.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  else
    grey = raw;
  const double scale = grey.depth() == CV_8U ? 1.0 / 255.0 : grey.depth() == CV_16U ? 1.0 / 65535.0 : 1.0;
  if (grey.depth() != CV_8U && grey.depth() != CV_16U && grey.depth() != CV_32F)
    return std::unexpected(fmt::format("{}: only 8-bit, 16-bit and float images are read", path.string()));
  grey.convertTo(out, CV_32F, scale);
  if (out.cols != width_px || out.rows != height_px) {
    return std::unexpected(fmt::format("{}: {}x{} pixels, but the calibration is {}x{}", path.string(), out.cols,
                                       out.rows, width_px, height_px));
  }
  return out;
}

}  // namespace

namespace {

// A camera file as the model it is, in the rover frame: a JPL model (CAHV, CAHVOR,
// CAHVORE) is given in that frame already; any other (a pinhole with OpenCV's distortion)
// is placed at rMc. Nothing is converted: stereo searches through the model itself. A
// Kalibr camchain gives camera `kalibr_name` of its own.
std::expected<core::Camera, core::InputError> ReadAnyCamera(const std::filesystem::path& path,
                                                            const std::string& kalibr_name) {
  if (!core::IsKalibrCamchain(path)) return core::ReadCamera(path);
  auto pinhole = core::ReadKalibrCamera(path, kalibr_name);
  if (!pinhole) return std::unexpected(pinhole.error());
  return core::Camera(*pinhole);
}

std::expected<core::PlacedCamera, core::InputError> ReadRoverCamera(const std::filesystem::path& path, const SE3& rMc,
                                                                    const std::string& kalibr_name) {
  auto m = ReadAnyCamera(path, kalibr_name);
  if (!m) return std::unexpected(m.error());
  if (m->As<core::PinholeCamera>()) return core::PlacedCamera{*m, rMc.Inverse()};
  return core::PlacedCamera{*m};
}

// The right camera from the left (p_right = R p_left + T): the extrinsics file's, else the
// scenario's R and T.
std::expected<core::StereoExtrinsics, core::Error> ReadExtrinsics(const StereoSequenceSpec& c) {
  core::StereoExtrinsics e{c.right_R, c.right_T_m};
  if (!c.extrinsics.empty()) {
    auto read = core::ReadStereoExtrinsics(c.extrinsics, c.left_camera);
    if (!read) return std::unexpected(AtSpecField("calibration.extrinsics", read.error().ToString()));
    e = *read;
  } else if (auto ok = core::CheckStereoExtrinsics(e); !ok) {
    return std::unexpected(AtSpecField("calibration.T", ok.error()));
  }
  return e;
}

std::expected<std::pair<core::PlacedCamera, core::PlacedCamera>, core::Error> ReadCalibration(
    const StereoSequenceSpec& c) {
  core::Mat3 body_to_camera;  // camera z forward (rover x), x right (-y), y down (-z)
  body_to_camera.col(0) = Vec3(0, -1, 0), body_to_camera.col(1) = Vec3(0, 0, -1), body_to_camera.col(2) = Vec3(1, 0, 0);
  const SE3 rMl(core::ExpSO3(Vec3(0, c.mount_tilt_deg * core::kDeg, 0)) * body_to_camera, Vec3(0, 0, c.mount_height_m));
  auto extrinsics = ReadExtrinsics(c);
  if (!extrinsics) return std::unexpected(extrinsics.error());
  const SE3 lMr_cam = SE3(extrinsics->R, extrinsics->T_m).Inverse();  // p_left = R^T (p_right - T)
  auto left = ReadRoverCamera(c.left_camera, rMl, "cam0");
  if (!left) return std::unexpected(AtSpecField("calibration.left", left.error().ToString()));
  auto right = ReadRoverCamera(c.right_camera, rMl * lMr_cam, "cam1");
  if (!right) return std::unexpected(AtSpecField("calibration.right", right.error().ToString()));
  if (left->model.width_px() != right->model.width_px() || left->model.height_px() != right->model.height_px())
    return std::unexpected(AtSpecField("calibration.right", "the left and right cameras differ in image size"));
  return std::pair{*left, *right};
}

// The rover's pose at each pair in the first pair's rover frame, from the odometry's
// per-step changes (dx, dy, dz in the previous rover frame; roll, pitch, yaw in deg).
std::expected<std::vector<SE3>, std::string> ReadOdometry(const std::filesystem::path& path, std::size_t pairs) {
  std::vector<SE3> poses{SE3()};
  if (path.empty()) return std::vector<SE3>(pairs, SE3());
  auto text = core::ReadTextFile(path);
  if (!text) return std::unexpected(text.error());
  std::istringstream in(*text);
  std::string line;
  for (int n = 1; std::getline(in, line) && poses.size() <= pairs; ++n) {
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double v[6];
    for (double& x : v)
      if (!(fields >> x) || !std::isfinite(x))
        return std::unexpected(
            fmt::format("{}:{}: needs six numbers dx_m,dy_m,dz_m,droll_deg,dpitch_deg,dyaw_deg", path.string(), n));
    const core::Mat3 R = core::ExpSO3(Vec3(0, 0, v[5] * core::kDeg)) * core::ExpSO3(Vec3(0, v[4] * core::kDeg, 0)) *
                         core::ExpSO3(Vec3(v[3] * core::kDeg, 0, 0));
    poses.push_back(poses.back() * SE3(R, Vec3(v[0], v[1], v[2])));
  }
  if (poses.size() != pairs) {
    return std::unexpected(fmt::format("{}: {} steps of odometry for {} pairs (one per step: pairs - 1)", path.string(),
                                       poses.size() - 1, pairs));
  }
  return poses;
}

}  // namespace

std::expected<StereoSequence, core::Error> OpenStereoSequence(const StereoSequenceSpec& c) {
  StereoSequence s;
  auto left = ListImages(c.left, c.first_pair, c.max_pairs);
  auto right = ListImages(c.right, c.first_pair, c.max_pairs);
  if (!left || !right)
    return std::unexpected(AtSpecField(left ? "right" : "left", left ? right.error() : left.error()));
  if (left->size() != right->size() || left->size() < 2) {
    return std::unexpected(core::Error::BadInput(
        fmt::format("{} left and {} right images: a stereo sequence needs as many of each, at least 2", left->size(),
                    right->size())));
  }
  s.left = std::move(*left), s.right = std::move(*right);
  auto cams = ReadCalibration(c);
  if (!cams) return std::unexpected(cams.error());
  s.left_r = cams->first, s.right_r = cams->second;
  auto poses = ReadOdometry(c.odometry, s.left.size());
  if (!poses) return std::unexpected(AtSpecField("odometry", poses.error()));
  s.sMr = std::move(*poses);
  s.odometry = !c.odometry.empty();
  return s;
}

std::expected<std::pair<cv::Mat, cv::Mat>, core::Error> ReadStereoPair(const StereoSequence& s, std::size_t k) {
  const int w = s.left_r.model.width_px(), h = s.left_r.model.height_px();
  auto l = ReadGrey(s.left[k], w, h);
  if (!l) return std::unexpected(core::Error::BadInput(l.error()));
  auto r = ReadGrey(s.right[k], w, h);
  if (!r) return std::unexpected(core::Error::BadInput(r.error()));
  return std::pair{*l, *r};
}

std::expected<StereoSequence, core::Error> OpenedStereoSequence(const StereoSequenceSpec& spec) {
  if (spec.opened) return *spec.opened;
  return OpenStereoSequence(spec);
}

}  // namespace homing::scenarios
