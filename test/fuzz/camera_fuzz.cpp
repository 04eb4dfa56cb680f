// Camera files: the first byte picks the format (OpenCV / ROS YAML, OpenCV or ViSP XML,
// JPL CAHVOR), the rest is the file; a camera or an error. The same bytes are read as a
// stereo rig's extrinsics (OpenCV R and T, a Kalibr camchain, a ROS camera_info pair with
// itself as the left camera) and as a Kalibr camera.
#include <cstddef>
#include <cstdint>

#include "fuzz_file.hpp"
#include "homing/core/camera_io.hpp"
#include "homing/core/stereo_extrinsics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".yaml", ".xml", ".cahvor", ".cahvore"};
  const auto file = homing::fuzz::WriteInput(data + 1, size - 1, kExtensions[data[0] % 4]);
  (void)homing::core::ReadCamera(file);
  (void)homing::core::ReadStereoExtrinsics(file, file);
  (void)homing::core::ReadKalibrCamera(file, "cam1");
  return 0;
}
