#pragma once
// Helpers the camera file readers share (camera_io.cpp, camera_io_jpl.cpp). Internal to core/.
#include <cstddef>
#include <expected>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "homing/core/input_error.hpp"

namespace homing::core::camera_text {

// The largest image side a camera file may give (a larger one is a damaged file).
inline constexpr int kMaxImageSidePx = 65535;

// An error in a camera file, at a line (0: unknown) and field.
InputError FileError(const std::filesystem::path& file, int line, std::string field, std::string message);
// A camera file's text; ReadTextFile checks existence without throwing (a name too long is
// its error too), and its message's file prefix is the InputError's own.
std::expected<std::string, InputError> ReadCameraText(const std::filesystem::path& path);
// Numbers separated by white space or commas.
std::expected<std::vector<double>, std::string> ParseNumbers(std::string_view text);
std::string Trim(std::string_view s);
// The 1-based line of a byte offset in text.
int LineOf(const std::string& text, std::ptrdiff_t offset);

}  // namespace homing::core::camera_text
