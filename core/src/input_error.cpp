#include "homing/core/input_error.hpp"
#include "homing/core/error.hpp"

#include <fmt/format.h>

namespace homing::core {

std::string InputError::ToString() const {
  if (file.empty() && line == 0) return field.empty() ? message : field + ": " + message;  // not placed yet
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

InputError Within(std::string_view parent, InputError error) {
  std::string field(parent);
  if (!error.field.empty()) field += (error.field.front() == '[' ? "" : ".") + error.field;
  error.field = std::move(field);
  return error;
}

std::string ShownInput(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && out.size() < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c == '\r')
      out += "\\r";
    else if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  if (out.size() >= max_chars && text.size() > max_chars) out += fmt::format("... ({} bytes)", text.size());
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
    case ErrorKind::kInterrupted:
      return "interrupted";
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
