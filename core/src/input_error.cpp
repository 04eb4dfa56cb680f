#include "homing/core/input_error.hpp"

#include <fmt/format.h>

namespace homing::core {

std::string InputError::ToString() const {
  std::string out = file.empty() ? std::string("<input>") : file.string();
  if (line > 0) {
    out += fmt::format(":{}", line);
    if (column > 0) out += fmt::format(":{}", column);
  }
  out += ": ";
  if (!field.empty()) out += field + ": ";
  out += message;
  return out;
}

}  // namespace homing::core
