#include "camera_storage.hpp"

#include <fmt/format.h>

#include <vector>

#include "camera_text.hpp"
#include "homing/core/yaml_nesting.hpp"

namespace homing::core::camera_text {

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
  } else if (node.isSeq() && node.size() > 0 && node[0].isSeq()) {
    // Kalibr: a sequence of rows of equal length.
    const int rows = static_cast<int>(node.size()), cols = static_cast<int>(node[0].size());
    m = cv::Mat(rows, cols, CV_64F);
    for (int r = 0; r < rows; ++r) {
      std::vector<double> row;
      node[r] >> row;
      if (static_cast<int>(row.size()) != cols || cols == 0)
        return std::unexpected(std::string("rows of unequal length"));
      for (int c = 0; c < cols; ++c) m.at<double>(r, c) = row[static_cast<std::size_t>(c)];
    }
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

// Opens an OpenCV / ROS calibration file (YAML or XML) as a FileStorage.
std::expected<void, InputError> OpenCameraStorage(const std::filesystem::path& path, cv::FileStorage& fs) {
  try {
    // OpenCV needs its "%YAML:1.0" header; ROS camera_info files are plain YAML 1.1.
    auto text = ReadCameraText(path);
    if (!text) return std::unexpected(text.error());
    // OpenCV's parsers read the buffer as a C string: a NUL byte inside an XML declaration
    // would send its XML parser past the end. No text format holds one, so it is the file's
    // error, at its line and column.
    if (const auto nul = text->find('\0'); nul != std::string::npos) {
      const auto line_start = text->rfind('\n', nul);
      const int column = static_cast<int>(nul - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
      return std::unexpected(
          InputError{path, LineOf(*text, static_cast<std::ptrdiff_t>(nul)), column, "", "a NUL byte: not a text file"});
    }
    const std::string ext = path.extension().string();
    const bool yaml = ext == ".yaml" || ext == ".yml";
    // OpenCV's YAML parser recurses per nesting level as yaml-cpp's does.
    if (auto e = yaml ? CheckYamlNesting(*text, path) : std::nullopt) return std::unexpected(*e);
    if (yaml && text->rfind("%YAML", 0) != 0) *text = "%YAML:1.0\n---\n" + *text;
    if (!fs.open(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY | (yaml ? cv::FileStorage::FORMAT_YAML : 0))) {
      return std::unexpected(FileError(path, 0, "", "cannot be parsed as OpenCV YAML/XML"));
    }
  } catch (const cv::Exception& e) {
    return std::unexpected(FileError(path, 0, "", fmt::format("parse error: {}", e.msg)));
  }
  return {};
}

}  // namespace homing::core::camera_text
