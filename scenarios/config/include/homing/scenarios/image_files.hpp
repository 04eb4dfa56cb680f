#pragma once
// Image and data files named by a printf pattern or found in a folder (private to
// scenarios/: the recorded sequence and the user's stereo pairs read them alike).
#include <fmt/format.h>
#include <fmt/printf.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

namespace homing::scenarios {

inline bool IsPattern(const std::string& s) { return s.find('%') != std::string::npos; }

// One integer conversion, %d or %0Nd with N <= 12 (and %% for a literal %), so that no
// pattern can ask for a gigabyte-wide field (img%999999999d.png).
inline bool IsFramePattern(const std::string& pattern) {
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    const std::string width = pattern.substr(i + 1, j - i - 1);
    if (j >= pattern.size() || pattern[j] != 'd' || width.size() > 2 || (!width.empty() && std::stoi(width) > 12))
      return false;
    ++conversions, i = j;
  }
  return conversions == 1;
}

// The pattern's file for frame k ("" if the pattern is not such a printf integer pattern).
inline std::string FrameFile(const std::string& pattern, int k) {
  if (!IsFramePattern(pattern)) return {};
  try {
    return fmt::sprintf(pattern, k);
  } catch (const fmt::format_error&) {
    return {};
  }
}

// An image file as cv::imread reads it, or why not: only regular files (a FIFO would
// block), and OpenCV's own throws (a header claiming 100000 x 100000 pixels) are errors.
inline std::expected<cv::Mat, std::string> ReadImage(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::unexpected(path.string() + ": not a regular file");
  try {
    cv::Mat raw = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
    if (raw.empty()) return std::unexpected(path.string() + ": not a readable image");
    return raw;
  } catch (const cv::Exception& e) {
    return std::unexpected(path.string() + ": not a readable image (" + e.msg + ")");
  }
}

inline bool IsImageFile(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* x : {".pgm", ".ppm", ".pnm", ".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"})
    if (e == x) return true;
  return false;
}

// The regular files of a folder that `keep` accepts, in name order (frame order for
// zero-padded numbering).
template <typename Keep>
std::vector<std::filesystem::path> FilesInNameOrder(const std::string& dir, Keep keep) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && keep(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace homing::scenarios
