#include "homing/core/atomic_file.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace homing::core {

std::expected<void, std::string> WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec)
      return std::unexpected(fmt::format("{}: cannot create directory: {}", path.parent_path().string(), ec.message()));
  }
  const std::filesystem::path tmp = path.string() + fmt::format(".tmp.{}", ::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr)
    return std::unexpected(fmt::format("{}: cannot open for writing: {}", tmp.string(), std::strerror(errno)));
  const bool wrote = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!(wrote && flushed && closed)) {
    const std::string why = std::strerror(errno);
    std::filesystem::remove(tmp, ec);
    return std::unexpected(fmt::format("{}: write failed: {}", path.string(), why));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return std::unexpected(fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  }
  return {};
}

std::expected<std::string, std::string> ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::unexpected(fmt::format("{}: file does not exist", path.string()));
  if (std::filesystem::is_directory(path, ec)) return std::unexpected(fmt::format("{}: is a directory", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace homing::core
