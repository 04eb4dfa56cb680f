#pragma once
// Image and data files named by a printf pattern or found in a folder (private to
// scenarios/: the recorded sequence and the user's stereo pairs read them alike).
#include <fmt/format.h>
#include <fmt/printf.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace homing::scenarios {

inline bool IsPattern(const std::string& s) { return s.find('%') != std::string::npos; }

// The pattern's file for frame k ("" if the pattern is not a printf integer pattern).
inline std::string FrameFile(const std::string& pattern, int k) {
  try {
    return fmt::sprintf(pattern, k);
  } catch (const fmt::format_error&) {
    return {};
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
