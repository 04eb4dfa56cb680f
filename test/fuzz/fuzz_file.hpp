#pragma once
// The readers that take a path get the fuzzer's bytes through a file of this process
// (rewritten each input), with the extension that selects the format.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace homing::fuzz {

inline std::filesystem::path WriteInput(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("homing-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / ("input" + extension);
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return file;
}

}  // namespace homing::fuzz
