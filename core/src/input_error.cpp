#include "homing/core/input_error.hpp"
#include "homing/core/error.hpp"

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

namespace homing::core {

std::string_view ToString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kBadInput:
      return "bad input";
    case ErrorKind::kUnreachable:
      return "unreachable goal";
    case ErrorKind::kIo:
      return "input/output";
    case ErrorKind::kInternal:
      break;
  }
  return "internal";
}

std::string Error::ToString() const {
  if (where.file.empty() && where.line == 0 && where.field.empty()) return where.message;
  return where.ToString();
}

}  // namespace homing::core
