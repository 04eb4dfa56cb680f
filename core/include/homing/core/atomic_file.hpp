#pragma once
// Outputs are written atomically: to a temporary file beside the target, flushed, then
// renamed over it, so a crash or a full disk never leaves a half-written result.
#include <cstddef>
#include <expected>
#include <filesystem>
#include <string>
#include <string_view>

namespace homing::core {

std::expected<void, std::string> WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// The largest input text file read (scenarios, .cao, cameras, poses): 64 MiB.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

// Reads a whole regular file of at most max_bytes (never a device, FIFO or directory:
// those are errors, not hangs or unbounded reads); the error names the file and the reason.
std::expected<std::string, std::string> ReadTextFile(const std::filesystem::path& path,
                                                     std::size_t max_bytes = kMaxInputFileBytes);

// ReadTextFile's message without its leading "file: " (for errors that name the file apart).
std::string WithoutFilePrefix(const std::string& message, const std::filesystem::path& file);

}  // namespace homing::core
