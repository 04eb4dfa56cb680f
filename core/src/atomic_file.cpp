#include "homing/core/atomic_file.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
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
    const std::string why = ec.message();  // before the clean-up overwrites ec
    std::filesystem::remove(tmp, ec);
    return std::unexpected(fmt::format("{}: cannot rename into place: {}", path.string(), why));
  }
  return {};
}

std::expected<std::string, std::string> ReadTextFile(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);  // stat: never blocks (a FIFO would, when opened)
  if (!std::filesystem::exists(status)) return std::unexpected(fmt::format("{}: file does not exist", path.string()));
  if (std::filesystem::is_directory(status)) return std::unexpected(fmt::format("{}: is a directory", path.string()));
  if (!std::filesystem::is_regular_file(status))
    return std::unexpected(fmt::format("{}: not a regular file (a device, FIFO or socket)", path.string()));
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes)
    return std::unexpected(
        fmt::format("{}: {} bytes, over the limit of {} for an input file", path.string(), size, max_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  std::string text(std::min<std::size_t>(max_bytes + 1, ec ? max_bytes + 1 : size + 1), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));  // a file grown since stat stops at the bound
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_bytes)
    return std::unexpected(fmt::format("{}: over the limit of {} bytes for an input file", path.string(), max_bytes));
  return text;
}

std::string WithoutFilePrefix(const std::string& message, const std::filesystem::path& file) {
  const std::string prefix = file.string() + ": ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

}  // namespace homing::core
