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

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_conversion.hpp"

namespace homing::core {
namespace {

InputError Error(const std::filesystem::path& file, int line, std::string field, std::string message) {
  return InputError{file, line, 0, std::move(field), std::move(message)};
}

// A camera file's text; ReadTextFile checks existence without throwing (a name too long
// is its error too), and its message's file prefix is the InputError's own.
std::expected<std::string, InputError> ReadCameraText(const std::filesystem::path& path) {
  auto text = ReadTextFile(path);
  if (!text) return std::unexpected(Error(path, 0, "", WithoutFilePrefix(text.error(), path)));
  return std::move(*text);
}

// ---------------------------------------------------------------- OpenCV / ROS YAML

std::expected<cv::Mat, std::string> ReadMatrixNode(const cv::FileNode& node) {
  cv::Mat m;
  if (node.isMap() && !node["data"].empty()) {
    // ROS camera_info: {rows, cols, data: [...]}
    const int rows = static_cast<int>(node["rows"]);
    const int cols = static_cast<int>(node["cols"]);
    std::vector<double> data;
    node["data"] >> data;
    // In 64 bits: rows x cols of a hostile file overflows int (found by camera_fuzz).
    if (rows <= 0 || cols <= 0 || static_cast<long long>(data.size()) != static_cast<long long>(rows) * cols) {
      return std::unexpected(
          fmt::format("rows x cols = {} x {} does not match {} data values", rows, cols, data.size()));
    }
    m = cv::Mat(rows, cols, CV_64F, data.data()).clone();
  } else if (node.isSeq()) {
    std::vector<double> data;
    node >> data;
    m = cv::Mat(data, true).reshape(1, 1);
  } else {
    node >> m;
  }
  if (m.empty()) return std::unexpected(std::string("not a matrix"));
  m.convertTo(m, CV_64F);
  return m;
}

// ---------------------------------------------------------------- JPL text format

std::expected<std::vector<double>, std::string> ParseNumbers(std::string_view text) {
  std::vector<double> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ',')) ++i;
    if (i >= text.size()) break;
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != ',') ++j;
    const std::string token(text.substr(i, j - i));
    double v = 0;
    auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || ptr != token.data() + token.size()) {
      return std::unexpected(fmt::format("'{}' is not a number", token));
    }
    if (!std::isfinite(v)) return std::unexpected(fmt::format("'{}' is not finite", token));
    out.push_back(v);
    i = j;
  }
  return out;
}

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

// ---------------------------------------------------------------- ViSP XML

int LineOf(const std::string& text, std::ptrdiff_t offset) {
  if (offset < 0) return 0;
  const auto end = text.begin() + std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(text.size()));
  return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
}

}  // namespace

namespace {

std::expected<PinholeCamera, InputError> ReadOpenCvCalibrationNodes(const std::filesystem::path& path) {
  cv::FileStorage fs;
  try {
    // OpenCV needs its "%YAML:1.0" header; ROS camera_info files are plain YAML 1.1.
    auto text = ReadCameraText(path);
    if (!text) return std::unexpected(text.error());
    // OpenCV's parsers read the buffer as a C string: a NUL byte inside an XML declaration
    // sent its XML parser past the end (SIGSEGV, camera_fuzz, 2026-12-20). No text format
    // holds one, so it is the file's error, at its line and column.
    if (const auto nul = text->find('\0'); nul != std::string::npos) {
      const auto line_start = text->rfind('\n', nul);
      const int column = static_cast<int>(nul - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
      return std::unexpected(
          InputError{path, LineOf(*text, static_cast<std::ptrdiff_t>(nul)), column, "", "a NUL byte: not a text file"});
    }
    const std::string ext = path.extension().string();
    const bool yaml = ext == ".yaml" || ext == ".yml";
    if (yaml && text->rfind("%YAML", 0) != 0) *text = "%YAML:1.0\n---\n" + *text;
    if (!fs.open(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY | (yaml ? cv::FileStorage::FORMAT_YAML : 0))) {
      return std::unexpected(Error(path, 0, "", "cannot be parsed as OpenCV YAML/XML"));
    }
  } catch (const cv::Exception& e) {
    return std::unexpected(Error(path, 0, "", fmt::format("parse error: {}", e.msg)));
  }
  PinholeCamera cam;
  const char* k_name = fs["camera_matrix"].empty() && !fs["K"].empty() ? "K" : "camera_matrix";
  const cv::FileNode k_node = fs[k_name];
  if (k_node.empty()) return std::unexpected(Error(path, 0, "camera_matrix", "missing"));
  auto K = ReadMatrixNode(k_node);
  if (!K) return std::unexpected(Error(path, 0, k_name, K.error()));
  if (K->rows != 3 || K->cols != 3) {
    return std::unexpected(Error(path, 0, k_name, fmt::format("must be 3x3 (got {}x{})", K->rows, K->cols)));
  }
  const auto k = [&](int r, int c) { return K->at<double>(r, c); };
  if (std::abs(k(0, 1)) > 1e-12) {
    return std::unexpected(Error(path, 0, k_name, fmt::format("skew K[0][1] = {} is not supported", k(0, 1))));
  }
  cam.fx = k(0, 0);
  cam.fy = k(1, 1);
  cam.cx = k(0, 2);
  cam.cy = k(1, 2);
  const char* d_name = "distortion_coefficients";  // OpenCV's and ROS's name; older files use D or dist_coeffs
  cv::FileNode d_node = fs[d_name];
  if (d_node.empty()) d_node = fs["dist_coeffs"];
  if (d_node.empty()) d_node = fs["D"];
  if (!d_node.empty()) {
    auto D = ReadMatrixNode(d_node);
    if (!D) return std::unexpected(Error(path, 0, d_name, D.error()));
    const int n = static_cast<int>(D->total());
    if (n != 0 && n != 4 && n != 5 && n != 8) {
      return std::unexpected(Error(path, 0, d_name,
                                   fmt::format("{} coefficients: only OpenCV's 4, 5 or 8 (k1 k2 p1 p2 [k3 [k4 k5 k6]]) "
                                               "are supported (thin-prism and tilt terms are not)",
                                               n)));
    }
    double c[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < n; ++i) c[i] = D->at<double>(i);
    cam.distortion = Distortion{c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]};
  }
  const cv::FileNode w = fs["image_width"], h = fs["image_height"];
  if (w.empty()) return std::unexpected(Error(path, 0, "image_width", "missing"));
  if (h.empty()) return std::unexpected(Error(path, 0, "image_height", "missing"));
  cam.width_px = static_cast<int>(w);
  cam.height_px = static_cast<int>(h);
  if (auto ok = cam.Validate(); !ok) return std::unexpected(Error(path, 0, "", ok.error()));
  return cam;
}

}  // namespace

// OpenCV throws from its node reads too (readRaw on a map, a bad type): every throw of a
// malformed file is its error, never an escape (found by camera_fuzz).
std::expected<PinholeCamera, InputError> ReadOpenCvCalibration(const std::filesystem::path& path) {
  try {
    return ReadOpenCvCalibrationNodes(path);
  } catch (const cv::Exception& e) {
    return std::unexpected(Error(path, 0, "", fmt::format("parse error: {}", e.msg)));
  } catch (const std::exception& e) {
    return std::unexpected(Error(path, 0, "", fmt::format("parse error: {}", e.what())));
  }
}

std::expected<void, std::string> WriteOpenCvCalibration(const std::filesystem::path& path,
                                                        const PinholeCamera& camera) {
  if (auto ok = camera.Validate(); !ok) return ok;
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

// A JPL model file's numeric entries: key -> (numbers, first line). Text entries (Model,
// Serial, Camera, Name) are skipped; a line without '=' continues the previous key.
using JplValues = std::map<std::string, std::pair<std::vector<double>, int>>;

std::expected<JplValues, InputError> ReadJplValues(std::string_view text, const std::filesystem::path& name) {
  JplValues values;
  std::string last_key;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    std::string line(text.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    if (Trim(line).empty()) {
      if (eol >= text.size()) break;
      continue;
    }
    const auto eq = line.find('=');
    std::string key, rest;
    if (eq == std::string::npos) {
      if (last_key.empty()) return std::unexpected(Error(name, line_no, "", "expected 'KEY = values'"));
      key = last_key;  // continuation of a multi-line entry (e.g. the covariance S)
      rest = line;
    } else {
      key = Trim(line.substr(0, eq));
      rest = line.substr(eq + 1);
      last_key = key;
    }
    static const char* kText[] = {"Model", "Serial", "Camera", "Name"};
    if (std::find(std::begin(kText), std::end(kText), key) != std::end(kText)) continue;
    auto numbers = ParseNumbers(rest);
    if (!numbers) return std::unexpected(Error(name, line_no, key, numbers.error()));
    auto& [vals, first_line] = values[key];
    if (vals.empty()) first_line = line_no;
    vals.insert(vals.end(), numbers->begin(), numbers->end());
    if (eol >= text.size()) break;
  }
  return values;
}

// C, A, H, V (required) and the image Dimensions.
std::expected<CahvCamera, InputError> JplCahv(JplValues& values, const std::filesystem::path& name, auto& vec3) {
  CahvCamera cahv;
  for (auto [key, dst] : {std::pair{"C", &cahv.C}, {"A", &cahv.A}, {"H", &cahv.H}, {"V", &cahv.V}}) {
    auto got = vec3(key, *dst);
    if (!got) return std::unexpected(got.error());
    if (!*got) return std::unexpected(Error(name, 0, key, "missing (C, A, H and V are required)"));
  }
  if (const auto it = values.find("Dimensions"); it != values.end()) {
    const auto& d = it->second.first;
    if (d.size() != 2 || d[0] < 0 || d[1] < 0 || d[0] != std::floor(d[0]) || d[1] != std::floor(d[1])) {
      return std::unexpected(Error(name, it->second.second, "Dimensions", "needs two non-negative integers"));
    }
    cahv.width_px = static_cast<int>(d[0]);
    cahv.height_px = static_cast<int>(d[1]);
  }
  if (auto ok = cahv.Validate(); !ok) return std::unexpected(Error(name, values["A"].second, "", ok.error()));
  return cahv;
}

// CAHVORE's model type T and linearity P.
std::expected<double, InputError> JplLinearity(JplValues& values, const std::filesystem::path& name) {
  int type = 1;
  double param = 0.0;
  if (const auto it = values.find("T"); it != values.end()) {
    if (it->second.first.size() != 1) return std::unexpected(Error(name, it->second.second, "T", "needs 1 integer"));
    type = static_cast<int>(it->second.first[0]);
  }
  if (const auto it = values.find("P"); it != values.end()) {
    if (it->second.first.size() != 1) return std::unexpected(Error(name, it->second.second, "P", "needs 1 number"));
    param = it->second.first[0];
  } else if (type == 3) {
    return std::unexpected(Error(name, 0, "P", "CAHVORE type 3 needs the linearity P"));
  }
  auto lin = CahvoreLinearity(type, param);
  if (!lin) return std::unexpected(Error(name, values["T"].second, "T", lin.error()));
  return *lin;
}

}  // namespace

std::expected<CahvModel, InputError> ParseJplCameraModel(std::string_view text, const std::filesystem::path& name) {
  auto read = ReadJplValues(text, name);
  if (!read) return std::unexpected(read.error());
  JplValues& values = *read;
  auto vec3 = [&](const char* key, Vec3& out) -> std::expected<bool, InputError> {
    const auto it = values.find(key);
    if (it == values.end()) return false;
    if (it->second.first.size() != 3) {
      return std::unexpected(
          Error(name, it->second.second, key, fmt::format("needs 3 numbers (got {})", it->second.first.size())));
    }
    out = Vec3(it->second.first[0], it->second.first[1], it->second.first[2]);
    return true;
  };
  auto cahv = JplCahv(values, name, vec3);
  if (!cahv) return std::unexpected(cahv.error());
  CahvorCamera cahvor{*cahv, cahv->A, Vec3::Zero()};
  auto has_o = vec3("O", cahvor.O);
  if (!has_o) return std::unexpected(has_o.error());
  auto has_r = vec3("R", cahvor.R);
  if (!has_r) return std::unexpected(has_r.error());
  if (*has_o != *has_r) {
    return std::unexpected(Error(name, 0, *has_o ? "R" : "O", "CAHVOR needs both O and R"));
  }
  Vec3 E;
  auto has_e = vec3("E", E);
  if (!has_e) return std::unexpected(has_e.error());
  if (!*has_o) {
    if (*has_e) return std::unexpected(Error(name, values["E"].second, "E", "CAHVORE needs O and R too"));
    return CahvModel{*cahv};
  }
  if (auto ok = cahvor.Validate(); !ok) return std::unexpected(Error(name, values["O"].second, "", ok.error()));
  if (!*has_e) return CahvModel{cahvor};
  auto lin = JplLinearity(values, name);
  if (!lin) return std::unexpected(lin.error());
  return CahvModel{CahvoreCamera{cahvor, E, *lin}};
}

std::expected<CahvModel, InputError> ReadJplCameraModel(const std::filesystem::path& path) {
  auto text = ReadCameraText(path);
  if (!text) return std::unexpected(text.error());
  return ParseJplCameraModel(*text, path);
}

std::string FormatJplCameraModel(const CahvModel& model) {
  const CahvCamera& cahv = std::visit(
      [](const auto& m) -> const CahvCamera& {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, CahvCamera>) {
          return m;
        } else if constexpr (std::is_same_v<T, CahvorCamera>) {
          return m.cahv;
        } else {
          return m.cahvor.cahv;
        }
      },
      model);
  const char* kind = std::holds_alternative<CahvCamera>(model)     ? "CAHV"
                     : std::holds_alternative<CahvorCamera>(model) ? "CAHVOR"
                                                                   : "CAHVORE";
  auto v3 = [](const char* key, const Vec3& v) {
    return fmt::format("{} = {:.17g} {:.17g} {:.17g}\n", key, v.x(), v.y(), v.z());
  };
  std::string out = fmt::format("# written by homing\nModel = {} = camera,cmod\n\n", kind);
  out += fmt::format("Dimensions = {} {}\n\n", cahv.width_px, cahv.height_px);
  out += v3("C", cahv.C) + v3("A", cahv.A) + v3("H", cahv.H) + v3("V", cahv.V);
  if (const auto* m = std::get_if<CahvorCamera>(&model)) out += v3("O", m->O) + v3("R", m->R);
  if (const auto* m = std::get_if<CahvoreCamera>(&model)) {
    out += v3("O", m->cahvor.O) + v3("R", m->cahvor.R) + v3("E", m->E);
    if (m->linearity == 1.0) {
      out += "T = 1\n";
    } else if (m->linearity == 0.0) {
      out += "T = 2\n";
    } else {
      out += fmt::format("T = 3\nP = {:.17g}\n", m->linearity);
    }
  }
  // Derived quantities, as JPL tools write them; readers recompute them.
  out += fmt::format("\nHs = {:.17g}\nHc = {:.17g}\nVs = {:.17g}\nVc = {:.17g}\n", cahv.Hs(), cahv.Hc(), cahv.Vs(),
                     cahv.Vc());
  return out;
}

std::expected<void, std::string> WriteJplCameraModel(const std::filesystem::path& path, const CahvModel& model) {
  return WriteFileAtomically(path, FormatJplCameraModel(model));
}

std::expected<PinholeCamera, InputError> ReadVispCameraXml(const std::filesystem::path& path,
                                                           const std::string& camera_name, bool prefer_distortion) {
  auto text = ReadCameraText(path);
  if (!text) return std::unexpected(text.error());
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text->data(), text->size());
  if (!parsed)
    return std::unexpected(Error(path, LineOf(*text, parsed.offset), "", std::string("XML: ") + parsed.description()));
  const pugi::xml_node root = doc.child("root");
  if (!root) return std::unexpected(Error(path, 0, "root", "missing <root> element (not a ViSP camera file)"));
  pugi::xml_node camera;
  for (pugi::xml_node c : root.children("camera")) {
    if (camera_name.empty() || Trim(c.child_value("name")) == camera_name) {
      camera = c;
      break;
    }
  }
  if (!camera) {
    return std::unexpected(
        Error(path, 0, "camera",
              camera_name.empty() ? "no <camera> element" : fmt::format("no <camera> named '{}'", camera_name)));
  }
  auto number = [&](const pugi::xml_node& parent, const char* tag) -> std::expected<double, InputError> {
    const pugi::xml_node n = parent.child(tag);
    const int line = LineOf(*text, (n ? n : parent).offset_debug());
    if (!n) return std::unexpected(Error(path, line, tag, "missing"));
    auto v = ParseNumbers(n.child_value());
    if (!v || v->size() != 1)
      return std::unexpected(Error(path, line, tag, fmt::format("'{}' is not a number", n.child_value())));
    return (*v)[0];
  };
  PinholeCamera cam;
  auto w = number(camera, "image_width");
  if (!w) return std::unexpected(w.error());
  auto h = number(camera, "image_height");
  if (!h) return std::unexpected(h.error());
  cam.width_px = static_cast<int>(*w);
  cam.height_px = static_cast<int>(*h);
  pugi::xml_node chosen;
  for (pugi::xml_node m : camera.children("model")) {
    const std::string type = Trim(m.child_value("type"));
    if (type == "perspectiveProjWithDistortion" && prefer_distortion) {
      chosen = m;
      break;
    }
    if (type == "perspectiveProjWithoutDistortion" && !chosen) chosen = m;
    if (type != "perspectiveProjWithDistortion" && type != "perspectiveProjWithoutDistortion") {
      return std::unexpected(Error(path, LineOf(*text, m.offset_debug()), "model.type",
                                   fmt::format("'{}' is not supported (perspective models only)", type)));
    }
  }
  if (!chosen)
    return std::unexpected(Error(path, LineOf(*text, camera.offset_debug()), "model", "no perspective model"));
  for (auto [tag, dst] : {std::pair{"px", &cam.fx}, {"py", &cam.fy}, {"u0", &cam.cx}, {"v0", &cam.cy}}) {
    auto v = number(chosen, tag);
    if (!v) return std::unexpected(v.error());
    *dst = *v;
  }
  if (Trim(chosen.child_value("type")) == "perspectiveProjWithDistortion") {
    // ViSP: u = u0 + px x (1 + kud r^2), which is OpenCV's model with k1 = kud.
    auto kud = number(chosen, "kud");
    if (!kud) return std::unexpected(kud.error());
    cam.distortion.k1 = *kud;
  }
  if (auto ok = cam.Validate(); !ok)
    return std::unexpected(Error(path, LineOf(*text, chosen.offset_debug()), "", ok.error()));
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
  if (auto ok = camera.Validate(); !ok) return ok;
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
    if (!pin) return std::unexpected(Error(path, 0, "", pin.error()));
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
      return std::unexpected(Error(path, 0, "Dimensions", "the image size (Dimensions = width height) is required"));
    return camera;
  }
  auto pinhole = ReadPinholeCamera(path);
  if (!pinhole) return std::unexpected(pinhole.error());
  return Camera(*pinhole);
}

}  // namespace homing::core
