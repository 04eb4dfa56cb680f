#include "homing/core/pose_io.hpp"
#include "homing/core/atomic_file.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "homing/core/so3.hpp"
#include "homing/core/svd.hpp"

namespace homing::core {

std::expected<SE3, InputError> ParsePose(std::string_view text, const std::filesystem::path& name) {
  std::vector<double> v;
  int line = 1, column = 1;
  int last_line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line, column = 1, ++i;
      continue;
    }
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == ',' || c == ';') {
      ++i, ++column;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && std::string_view(" \t\r\n,;#").find(text[j]) == std::string_view::npos) ++j;
    double x = 0.0;
    const auto [end, ec] = std::from_chars(text.data() + i, text.data() + j, x);
    if (ec != std::errc() || end != text.data() + j || !std::isfinite(x)) {
      return std::unexpected(InputError{name, line, column, fmt::format("value {}", v.size() + 1),
                                        fmt::format("'{}' is not a finite number", text.substr(i, j - i))});
    }
    v.push_back(x);
    last_line = line;
    column += static_cast<int>(j - i);
    i = j;
  }
  if (v.size() == 6) {  // ViSP vpPoseVector: translation, then theta-u
    return SE3(ExpSO3(Vec3(v[3], v[4], v[5])), Vec3(v[0], v[1], v[2]));
  }
  if (v.size() == 12 || v.size() == 16) {
    Mat3 R;
    Vec3 t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = v[4 * r + c];
      t[r] = v[4 * r + 3];
    }
    if (v.size() == 16 &&
        (std::abs(v[12]) > 1e-9 || std::abs(v[13]) > 1e-9 || std::abs(v[14]) > 1e-9 || std::abs(v[15] - 1.0) > 1e-9)) {
      return std::unexpected(InputError{name, last_line, 0, "row 4", "the last row of a pose matrix must be 0 0 0 1"});
    }
    const double orth = (R.transpose() * R - Mat3::Identity()).norm();
    if (orth > 1e-5 || R.determinant() < 0) {
      return std::unexpected(InputError{
          name, 0, 0, "rotation",
          fmt::format("the 3 x 3 block is not a rotation (|R^T R - I| = {:.2g}, det {:.4f})", orth, R.determinant())});
    }
    // Re-orthonormalise what a text file rounded.
    const Svd3 svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return SE3(svd.matrixU() * svd.matrixV().transpose(), t);
  }
  return std::unexpected(InputError{
      name, 0, 0, "pose", fmt::format("expected 6 numbers (t, theta-u), 12 or 16 (a matrix); found {}", v.size())});
}

std::expected<SE3, InputError> ReadPoseFile(const std::filesystem::path& path) {
  auto text = ReadTextFile(path);
  if (!text) return std::unexpected(InputError{path, 0, 0, "", WithoutFilePrefix(text.error(), path)});
  return ParsePose(*text, path);
}

}  // namespace homing::core
