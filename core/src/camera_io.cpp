#include "homing/core/camera_io.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>
#include <pugixml.hpp>
#include <sstream>

#include "camera_storage.hpp"
#include "camera_text.hpp"
#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_conversion.hpp"

namespace homing::core {

using camera_text::FileError;
using camera_text::LineOf;
using camera_text::OpenCameraStorage;
using camera_text::ParseNumbers;
using camera_text::ReadCameraText;
using camera_text::ReadMatrixNode;
using camera_text::Trim;
namespace {

// distortion_coefficients (or dist_coeffs, D): OpenCV's 4, 5 or 8 terms.
std::expected<void, InputError> ReadDistortionNode(const cv::FileStorage& fs, const std::filesystem::path& path,
                                                   PinholeCamera& cam) {
  const char* d_name = "distortion_coefficients";  // OpenCV's and ROS's name; older files use D or dist_coeffs
  cv::FileNode d_node = fs[d_name];
  if (d_node.empty()) d_node = fs["dist_coeffs"];
  if (d_node.empty()) d_node = fs["D"];
  if (d_node.empty()) return {};
  auto D = ReadMatrixNode(d_node);
  if (!D) return std::unexpected(FileError(path, 0, d_name, D.error()));
  const int n = static_cast<int>(D->total());
  if (n != 0 && n != 4 && n != 5 && n != 8) {
    return std::unexpected(
        FileError(path, 0, d_name,
                  fmt::format("{} coefficients: only OpenCV's 4, 5 or 8 (k1 k2 p1 p2 [k3 [k4 k5 k6]]) "
                              "are supported (thin-prism and tilt terms are not)",
                              n)));
  }
  double c[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < n; ++i) c[i] = D->at<double>(i);
  cam.distortion = Distortion{c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]};
  return {};
}

std::expected<PinholeCamera, InputError> ReadOpenCvCalibrationNodes(const std::filesystem::path& path) {
  cv::FileStorage fs;
  if (auto ok = OpenCameraStorage(path, fs); !ok) return std::unexpected(ok.error());
  PinholeCamera cam;
  const char* k_name = fs["camera_matrix"].empty() && !fs["K"].empty() ? "K" : "camera_matrix";
  const cv::FileNode k_node = fs[k_name];
  if (k_node.empty()) return std::unexpected(FileError(path, 0, "camera_matrix", "missing"));
  auto K = ReadMatrixNode(k_node);
  if (!K) return std::unexpected(FileError(path, 0, k_name, K.error()));
  if (K->rows != 3 || K->cols != 3) {
    return std::unexpected(FileError(path, 0, k_name, fmt::format("must be 3x3 (got {}x{})", K->rows, K->cols)));
  }
  const auto k = [&](int r, int c) { return K->at<double>(r, c); };
  if (std::abs(k(0, 1)) > 1e-12) {
    return std::unexpected(FileError(path, 0, k_name, fmt::format("skew K[0][1] = {} is not supported", k(0, 1))));
  }
  cam.fx = k(0, 0);
  cam.fy = k(1, 1);
  cam.cx = k(0, 2);
  cam.cy = k(1, 2);
  if (auto ok = ReadDistortionNode(fs, path, cam); !ok) return std::unexpected(ok.error());
  for (auto [tag, side] : {std::pair{"image_width", &cam.width_px}, {"image_height", &cam.height_px}}) {
    const cv::FileNode n = fs[tag];
    if (n.empty()) return std::unexpected(FileError(path, 0, tag, "missing"));
    if (!n.isInt() && !n.isReal()) return std::unexpected(FileError(path, 0, tag, "must be a whole number of px"));
    // Read as a double and checked before the conversion: OpenCV's own int conversion
    // saturates a number beyond int's range.
    const double v = static_cast<double>(n);
    if (!(v >= 0.0 && v <= camera_text::kMaxImageSidePx) || v != std::floor(v))
      return std::unexpected(FileError(
          path, 0, tag, fmt::format("{} is not a whole number in [0, {}] px", v, camera_text::kMaxImageSidePx)));
    *side = static_cast<int>(v);
  }
  if (auto ok = cam.Validate(); !ok) return std::unexpected(FileError(path, 0, ok.error().field, ok.error().message));
  return cam;
}

}  // namespace

// OpenCV throws from its node reads too (readRaw on a map, a bad type): every throw of a
// malformed file is its error, never an escape (found by camera_fuzz).
std::expected<PinholeCamera, InputError> ReadOpenCvCalibration(const std::filesystem::path& path) {
  try {
    return ReadOpenCvCalibrationNodes(path);
  } catch (const cv::Exception& e) {
    return std::unexpected(FileError(path, 0, "", fmt::format("parse error: {}", e.msg)));
  } catch (const std::exception& e) {
    return std::unexpected(FileError(path, 0, "", fmt::format("parse error: {}", e.what())));
  }
}

std::expected<void, std::string> WriteOpenCvCalibration(const std::filesystem::path& path,
                                                        const PinholeCamera& camera) {
  if (auto ok = camera.Validate(); !ok) return std::unexpected(ok.error().ToString());
  try {
    cv::FileStorage fs(path.extension() == ".xml" ? ".xml" : ".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "image_width" << camera.width_px << "image_height" << camera.height_px;
    const cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    fs << "camera_matrix" << K;
    const auto d = camera.distortion.ToArray();
    const bool rational = d[5] != 0 || d[6] != 0 || d[7] != 0;
    cv::Mat D(1, rational ? 8 : 5, CV_64F);
    for (int i = 0; i < D.cols; ++i) D.at<double>(i) = d[i];
    fs << "distortion_coefficients" << D;
    return WriteFileAtomically(path, fs.releaseAndGetString());
  } catch (const cv::Exception& e) {
    return std::unexpected(fmt::format("{}: {}", path.string(), e.msg));
  }
}

namespace {

// A ViSP camera file's one number in <tag>, with its line for errors.
std::expected<double, InputError> XmlNumber(const std::filesystem::path& path, const std::string& text,
                                            const pugi::xml_node& parent, const char* tag) {
  const pugi::xml_node n = parent.child(tag);
  const int line = LineOf(text, (n ? n : parent).offset_debug());
  if (!n) return std::unexpected(FileError(path, line, tag, "missing"));
  auto v = ParseNumbers(n.child_value());
  if (!v || v->size() != 1)
    return std::unexpected(FileError(path, line, tag, fmt::format("'{}' is not a number", n.child_value())));
  return (*v)[0];
}

// The <model> to read: the distorted one when preferred and present, else the undistorted.
std::expected<pugi::xml_node, InputError> VispModel(const std::filesystem::path& path, const std::string& text,
                                                    const pugi::xml_node& camera, bool prefer_distortion) {
  pugi::xml_node chosen;
  for (pugi::xml_node m : camera.children("model")) {
    const std::string type = Trim(m.child_value("type"));
    if (type == "perspectiveProjWithDistortion" && prefer_distortion) return m;
    if (type == "perspectiveProjWithoutDistortion" && !chosen) chosen = m;
    if (type != "perspectiveProjWithDistortion" && type != "perspectiveProjWithoutDistortion") {
      return std::unexpected(FileError(path, LineOf(text, m.offset_debug()), "model.type",
                                       fmt::format("'{}' is not supported (perspective models only)", type)));
    }
  }
  if (!chosen)
    return std::unexpected(FileError(path, LineOf(text, camera.offset_debug()), "model", "no perspective model"));
  return chosen;
}

}  // namespace

std::expected<PinholeCamera, InputError> ReadVispCameraXml(const std::filesystem::path& path,
                                                           const std::string& camera_name, bool prefer_distortion) {
  auto text = ReadCameraText(path);
  if (!text) return std::unexpected(text.error());
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text->data(), text->size());
  if (!parsed)
    return std::unexpected(
        FileError(path, LineOf(*text, parsed.offset), "", std::string("XML: ") + parsed.description()));
  const pugi::xml_node root = doc.child("root");
  if (!root) return std::unexpected(FileError(path, 0, "root", "missing <root> element (not a ViSP camera file)"));
  pugi::xml_node camera;
  for (pugi::xml_node c : root.children("camera")) {
    if (camera_name.empty() || Trim(c.child_value("name")) == camera_name) {
      camera = c;
      break;
    }
  }
  if (!camera) {
    return std::unexpected(
        FileError(path, 0, "camera",
                  camera_name.empty() ? "no <camera> element" : fmt::format("no <camera> named '{}'", camera_name)));
  }
  PinholeCamera cam;
  auto w = XmlNumber(path, *text, camera, "image_width");
  if (!w) return std::unexpected(w.error());
  auto h = XmlNumber(path, *text, camera, "image_height");
  if (!h) return std::unexpected(h.error());
  for (auto [tag, v] : {std::pair{"image_width", *w}, {"image_height", *h}}) {
    if (!(v >= 0.0 && v <= camera_text::kMaxImageSidePx))  // checked before the conversion to int
      return std::unexpected(
          FileError(path, 0, tag, fmt::format("{} is not in [0, {}] px", v, camera_text::kMaxImageSidePx)));
  }
  cam.width_px = static_cast<int>(*w);
  cam.height_px = static_cast<int>(*h);
  auto chosen = VispModel(path, *text, camera, prefer_distortion);
  if (!chosen) return std::unexpected(chosen.error());
  for (auto [tag, dst] : {std::pair{"px", &cam.fx}, {"py", &cam.fy}, {"u0", &cam.cx}, {"v0", &cam.cy}}) {
    auto v = XmlNumber(path, *text, *chosen, tag);
    if (!v) return std::unexpected(v.error());
    *dst = *v;
  }
  if (Trim(chosen->child_value("type")) == "perspectiveProjWithDistortion") {
    // ViSP: u = u0 + px x (1 + kud r^2), which is OpenCV's model with k1 = kud.
    auto kud = XmlNumber(path, *text, *chosen, "kud");
    if (!kud) return std::unexpected(kud.error());
    cam.distortion.k1 = *kud;
  }
  if (auto ok = cam.Validate(); !ok)
    return std::unexpected(
        FileError(path, LineOf(*text, chosen->offset_debug()), ok.error().field, ok.error().message));
  return cam;
}

double FitVispKdu(const PinholeCamera& camera) {
  // Least squares over a grid of distorted pixels: x_u - x_d = kdu x_d r_d^2 (normalised).
  double num = 0.0, den = 0.0;
  for (int j = 0; j <= 20; ++j) {
    for (int i = 0; i <= 20; ++i) {
      const Vec2 xd((i * (camera.width_px - 1) / 20.0 - camera.cx) / camera.fx,
                    (j * (camera.height_px - 1) / 20.0 - camera.cy) / camera.fy);
      const auto xu = camera.Undistort(xd);
      if (!xu) continue;
      const double r2 = xd.squaredNorm();
      for (int k = 0; k < 2; ++k) {
        const double a = xd[k] * r2;
        num += a * ((*xu)[k] - xd[k]);
        den += a * a;
      }
    }
  }
  return den > 0.0 ? num / den : 0.0;
}

std::expected<void, std::string> WriteVispCameraXml(const std::filesystem::path& path, const PinholeCamera& camera,
                                                    const std::string& camera_name) {
  if (auto ok = camera.Validate(); !ok) return std::unexpected(ok.error().ToString());
  const Distortion& d = camera.distortion;
  if (d.k2 != 0 || d.p1 != 0 || d.p2 != 0 || d.k3 != 0 || d.k4 != 0 || d.k5 != 0 || d.k6 != 0) {
    return std::unexpected(
        fmt::format("{}: ViSP's perspective model holds only k1 (kud); this camera has more terms", path.string()));
  }
  pugi::xml_document doc;
  pugi::xml_node root = doc.append_child("root");
  pugi::xml_node cam = root.append_child("camera");
  cam.append_child("name").text() = camera_name.c_str();
  cam.append_child("image_width").text() = camera.width_px;
  cam.append_child("image_height").text() = camera.height_px;
  auto model = [&](const char* type) {
    pugi::xml_node m = cam.append_child("model");
    m.append_child("type").text() = type;
    for (auto [tag, v] : {std::pair{"px", camera.fx}, {"py", camera.fy}, {"u0", camera.cx}, {"v0", camera.cy}}) {
      m.append_child(tag).text() = fmt::format("{:.17g}", v).c_str();
    }
    return m;
  };
  model("perspectiveProjWithoutDistortion");
  pugi::xml_node m = model("perspectiveProjWithDistortion");
  m.append_child("kud").text() = fmt::format("{:.17g}", d.k1).c_str();
  m.append_child("kdu").text() = fmt::format("{:.17g}", FitVispKdu(camera)).c_str();
  std::ostringstream ss;
  doc.save(ss, "  ");
  return WriteFileAtomically(path, ss.str());
}

std::expected<PinholeCamera, InputError> ReadPinholeCamera(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".xml") {
    auto text = ReadCameraText(path);
    if (!text) return std::unexpected(text.error());
    if (text->find("<opencv_storage>") != std::string::npos) return ReadOpenCvCalibration(path);
    return ReadVispCameraXml(path);
  }
  if (ext == ".cahv" || ext == ".cahvor" || ext == ".cahvore" || ext == ".cmod") {
    auto model = ReadJplCameraModel(path);
    if (!model) return std::unexpected(model.error());
    std::expected<PinholeFromCahv, std::string> pin = std::unexpected(std::string("CAHVORE is not a pinhole model"));
    if (const auto* m = std::get_if<CahvCamera>(&*model)) pin = CahvToPinhole(*m);
    if (const auto* m = std::get_if<CahvorCamera>(&*model)) pin = CahvorToPinhole(*m);
    if (!pin) return std::unexpected(FileError(path, 0, "", pin.error()));
    return pin->camera;
  }
  return ReadOpenCvCalibration(path);
}

std::expected<Camera, InputError> ReadCamera(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".cahv" || ext == ".cahvor" || ext == ".cahvore" || ext == ".cmod") {
    auto model = ReadJplCameraModel(path);
    if (!model) return std::unexpected(model.error());
    auto camera = std::visit([](const auto& m) { return Camera(m); }, *model);
    if (camera.width_px() <= 0 || camera.height_px() <= 0)
      return std::unexpected(
          FileError(path, 0, "Dimensions", "the image size (Dimensions = width height) is required"));
    return camera;
  }
  auto pinhole = ReadPinholeCamera(path);
  if (!pinhole) return std::unexpected(pinhole.error());
  return Camera(*pinhole);
}

}  // namespace homing::core
