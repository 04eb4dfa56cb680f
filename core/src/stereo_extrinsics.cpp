#include "homing/core/stereo_extrinsics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "camera_storage.hpp"
#include "camera_text.hpp"
#include "homing/core/yaml_nesting.hpp"

namespace homing::core {
namespace {

using camera_text::FileError;

std::expected<cv::Mat, InputError> Matrix(const cv::FileNode& node, const std::filesystem::path& path,
                                          const std::string& name, int rows, int cols) {
  if (node.empty()) return std::unexpected(FileError(path, 0, name, "missing"));
  auto m = camera_text::ReadMatrixNode(node);
  if (!m) return std::unexpected(FileError(path, 0, name, m.error()));
  if (m->total() == static_cast<std::size_t>(rows * cols)) *m = m->reshape(1, rows);
  if (m->rows != rows || m->cols != cols)
    return std::unexpected(
        FileError(path, 0, name, fmt::format("must be {}x{} (got {}x{})", rows, cols, m->rows, m->cols)));
  for (int i = 0; i < rows * cols; ++i)
    if (!std::isfinite(m->at<double>(i / cols, i % cols)))
      return std::unexpected(FileError(path, 0, name, "holds a number that is not finite"));
  return *m;
}

Mat3 ToMat3(const cv::Mat& m) {
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m.at<double>(r, c);
  return R;
}

// A Kalibr file as YAML, its nesting bounded first (yaml-cpp's parser is recursive).
std::expected<YAML::Node, InputError> LoadKalibrYaml(const std::filesystem::path& path) {
  auto text = camera_text::ReadCameraText(path);
  if (!text) return std::unexpected(text.error());
  if (auto e = CheckYamlNesting(*text, path)) return std::unexpected(*e);
  return YAML::Load(*text);
}

InputError KalibrError(const std::filesystem::path& path, const YAML::Node& node, std::string field,
                       std::string message) {
  const int line = node && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  return FileError(path, line, std::move(field), std::move(message));
}

// cam.key as exactly n finite numbers.
std::expected<std::vector<double>, InputError> KalibrNumbers(const std::filesystem::path& path, const YAML::Node& cam,
                                                             const std::string& name, const std::string& key,
                                                             std::size_t n) {
  const YAML::Node node = cam[key];
  if (!node) return std::unexpected(FileError(path, 0, name + "." + key, "missing"));
  if (!node.IsSequence() || node.size() != n)
    return std::unexpected(KalibrError(path, node, name + "." + key, fmt::format("must be {} numbers", n)));
  std::vector<double> v;
  for (const auto& x : node) v.push_back(x.as<double>());
  for (double x : v)
    if (!std::isfinite(x)) return std::unexpected(KalibrError(path, node, name + "." + key, "must be finite"));
  return v;
}

// Kalibr: cam1's T_cn_cnm1 maps cam0's points into cam1's: p_1 = T p_0.
std::expected<StereoExtrinsics, InputError> FromKalibr(const std::filesystem::path& path) {
  const auto loaded = LoadKalibrYaml(path);
  if (!loaded) return std::unexpected(loaded.error());
  const YAML::Node& root = *loaded;
  const YAML::Node T = root["cam1"] ? root["cam1"]["T_cn_cnm1"] : YAML::Node();
  if (!T) return std::unexpected(FileError(path, 0, "cam1.T_cn_cnm1", "missing"));
  if (!T.IsSequence() || T.size() != 4)
    return std::unexpected(KalibrError(path, T, "cam1.T_cn_cnm1", "must be 4 rows of 4 numbers"));
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    const YAML::Node line = T[r];
    if (!line.IsSequence() || line.size() != 4)
      return std::unexpected(KalibrError(path, line, "cam1.T_cn_cnm1", "must be 4 rows of 4 numbers"));
    for (int c = 0; c < 4; ++c) M(r, c) = line[c].as<double>();
  }
  if (!M.allFinite()) return std::unexpected(KalibrError(path, T, "cam1.T_cn_cnm1", "must be finite"));
  return StereoExtrinsics{M.topLeftCorner<3, 3>(), M.topRightCorner<3, 1>()};
}

// ROS camera_info pair: p_rect = R_rect p in each camera; the right's projection matrix
// holds (Tx, Ty) = -(f B) in the rectified frame: p_rect_right = p_rect_left + (Tx/fx, Ty/fy, 0).
std::expected<StereoExtrinsics, InputError> FromCameraInfo(const cv::FileStorage& right,
                                                           const std::filesystem::path& path,
                                                           const std::filesystem::path& left_camera) {
  auto P = Matrix(right["projection_matrix"], path, "projection_matrix", 3, 4);
  auto Rr = Matrix(right["rectification_matrix"], path, "rectification_matrix", 3, 3);
  if (!P) return std::unexpected(P.error());
  if (!Rr) return std::unexpected(Rr.error());
  if (left_camera.empty())
    return std::unexpected(FileError(path, 0, "", "a ROS camera_info pair needs the left camera's file too"));
  cv::FileStorage left;
  if (auto ok = camera_text::OpenCameraStorage(left_camera, left); !ok) return std::unexpected(ok.error());
  auto Rl = Matrix(left["rectification_matrix"], left_camera, "rectification_matrix", 3, 3);
  if (!Rl) return std::unexpected(Rl.error());
  const double fx = P->at<double>(0, 0), fy = P->at<double>(1, 1);
  if (!(fx > 0.0 && fy > 0.0))
    return std::unexpected(FileError(path, 0, "projection_matrix", "its focal lengths must be > 0"));
  const Vec3 t(P->at<double>(0, 3) / fx, P->at<double>(1, 3) / fy, 0.0);
  const Mat3 R_right = ToMat3(*Rr);
  return StereoExtrinsics{R_right.transpose() * ToMat3(*Rl), R_right.transpose() * t};
}

std::expected<StereoExtrinsics, InputError> ReadNodes(const std::filesystem::path& path,
                                                      const std::filesystem::path& left_camera) {
  if (IsKalibrCamchain(path)) return FromKalibr(path);
  cv::FileStorage fs;
  if (auto ok = camera_text::OpenCameraStorage(path, fs); !ok) return std::unexpected(ok.error());
  if (!fs["projection_matrix"].empty()) return FromCameraInfo(fs, path, left_camera);
  if (fs["R"].empty() || fs["T"].empty())
    return std::unexpected(FileError(path, 0, fs["R"].empty() ? "R" : "T",
                                     "missing: extrinsics are OpenCV's R and T, a Kalibr camchain (cam1.T_cn_cnm1) "
                                     "or the right camera's ROS camera_info"));
  auto R = Matrix(fs["R"], path, "R", 3, 3);
  if (!R) return std::unexpected(R.error());
  auto T = Matrix(fs["T"], path, "T", 3, 1);
  if (!T) return std::unexpected(T.error());
  return StereoExtrinsics{ToMat3(*R), Vec3(T->at<double>(0), T->at<double>(1), T->at<double>(2))};
}

template <typename F>
auto Guarded(const std::filesystem::path& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const cv::Exception& e) {
    return std::unexpected(FileError(path, 0, "", fmt::format("parse error: {}", e.msg)));
  } catch (const std::exception& e) {
    return std::unexpected(FileError(path, 0, "", fmt::format("parse error: {}", e.what())));
  }
}

}  // namespace

std::expected<StereoExtrinsics, InputError> ReadStereoExtrinsics(const std::filesystem::path& path,
                                                                 const std::filesystem::path& left_camera) {
  auto e = Guarded(path, [&] { return ReadNodes(path, left_camera); });
  if (!e) return e;
  if (auto ok = CheckStereoExtrinsics(*e); !ok) return std::unexpected(FileError(path, 0, "T", ok.error()));
  return e;
}

std::expected<void, std::string> CheckStereoExtrinsics(const StereoExtrinsics& e) {
  if (!(std::abs(e.R.determinant() - 1.0) < 1e-4 && (e.R * e.R.transpose()).isIdentity(1e-4)))
    return std::unexpected(std::string("R is not a rotation matrix"));
  const double b = e.T_m.norm();
  if (!(b >= 0.01 && b <= 5.0))
    return std::unexpected(fmt::format(
        "a baseline of {:.6g} m: units? homing reads metres, outside [0.01, 5] m the calibration is almost surely "
        "in other units (OpenCV's T is in the units of the target's squares, often mm)",
        b));
  return {};
}

bool IsKalibrCamchain(const std::filesystem::path& path) {
  const auto ext = path.extension().string();
  if (ext != ".yaml" && ext != ".yml") return false;
  try {
    const auto root = LoadKalibrYaml(path);
    return root && root->IsMap() && (*root)["cam0"] && (*root)["cam0"].IsMap() && (*root)["cam0"]["intrinsics"];
  } catch (const std::exception&) {
    return false;
  }
}

std::expected<PinholeCamera, InputError> ReadKalibrCamera(const std::filesystem::path& path, const std::string& name) {
  return Guarded(path, [&]() -> std::expected<PinholeCamera, InputError> {
    const auto root = LoadKalibrYaml(path);
    if (!root) return std::unexpected(root.error());
    const YAML::Node cam = (*root)[name];
    if (!cam || !cam.IsMap()) return std::unexpected(FileError(path, 0, name, "missing"));
    const std::string model = cam["camera_model"] ? cam["camera_model"].as<std::string>() : "pinhole";
    const std::string dist = cam["distortion_model"] ? cam["distortion_model"].as<std::string>() : "none";
    if (model != "pinhole")
      return std::unexpected(
          KalibrError(path, cam["camera_model"], name + ".camera_model", fmt::format("'{}': only pinhole", model)));
    if (dist != "radtan" && dist != "none")
      return std::unexpected(KalibrError(path, cam["distortion_model"], name + ".distortion_model",
                                         fmt::format("'{}': only radtan (k1 k2 p1 p2) or none", dist)));
    auto k = KalibrNumbers(path, cam, name, "intrinsics", 4);
    auto size = KalibrNumbers(path, cam, name, "resolution", 2);
    if (!k) return std::unexpected(k.error());
    if (!size) return std::unexpected(size.error());
    PinholeCamera c;
    c.fx = (*k)[0], c.fy = (*k)[1], c.cx = (*k)[2], c.cy = (*k)[3];
    const double w = (*size)[0], h = (*size)[1];
    if (!(w >= 1 && h >= 1 && w <= camera_text::kMaxImageSidePx && h <= camera_text::kMaxImageSidePx) ||
        w != std::floor(w) || h != std::floor(h))
      return std::unexpected(
          KalibrError(path, cam["resolution"], name + ".resolution", "must be [width, height] in [1, 65535] px"));
    c.width_px = static_cast<int>(w), c.height_px = static_cast<int>(h);
    if (dist == "radtan") {
      auto d = KalibrNumbers(path, cam, name, "distortion_coeffs", 4);
      if (!d) return std::unexpected(d.error());
      c.distortion.k1 = (*d)[0], c.distortion.k2 = (*d)[1], c.distortion.p1 = (*d)[2], c.distortion.p2 = (*d)[3];
    }
    if (auto ok = c.Validate(); !ok)
      return std::unexpected(FileError(path, 0, name + "." + ok.error().field, ok.error().message));
    return c;
  });
}

}  // namespace homing::core
