#pragma once
// Outputs are written atomically: to a temporary file beside the target, flushed, then
// renamed over it, so a crash or a full disk never leaves a half-written result.
#include <expected>
#include <filesystem>
#include <string>
#include <string_view>

namespace homing::core {

std::expected<void, std::string> WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// Reads a whole text file; the error names the file and the reason.
std::expected<std::string, std::string> ReadTextFile(const std::filesystem::path& path);

}  // namespace homing::core
