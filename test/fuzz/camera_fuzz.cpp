// Camera files: the first byte picks the format (OpenCV / ROS YAML, OpenCV or ViSP XML,
// JPL CAHVOR), the rest is the file; a camera or an error.
#include <cstddef>
#include <cstdint>

#include "fuzz_file.hpp"
#include "homing/core/camera_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".yaml", ".xml", ".cahvor", ".cahvore"};
  const auto file = homing::fuzz::WriteInput(data + 1, size - 1, kExtensions[data[0] % 4]);
  (void)homing::core::ReadCamera(file);
  return 0;
}
