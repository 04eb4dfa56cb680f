// Pose files (t and theta-u, or a 3x4 / 4x4 matrix): a pose or an error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "homing/core/pose_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)homing::core::ParsePose(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.pos");
  return 0;
}
