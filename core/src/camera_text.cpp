#include "camera_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "homing/core/atomic_file.hpp"

namespace homing::core::camera_text {

InputError FileError(const std::filesystem::path& file, int line, std::string field, std::string message) {
  return InputError{file, line, 0, std::move(field), std::move(message)};
}

std::expected<std::string, InputError> ReadCameraText(const std::filesystem::path& path) {
  auto text = ReadTextFile(path);
  if (!text) return std::unexpected(FileError(path, 0, "", WithoutFilePrefix(text.error(), path)));
  return std::move(*text);
}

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

int LineOf(const std::string& text, std::ptrdiff_t offset) {
  if (offset < 0) return 0;
  const auto end = text.begin() + std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(text.size()));
  return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
}

}  // namespace homing::core::camera_text
