// .cao line models (ViSP's format, homing's reader): any bytes give a model or an error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "homing/models/cao_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto model = homing::models::ParseCao(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.cao");
  if (model) (void)homing::models::FormatCao(*model);  // what was read can be written back
  return 0;
}
