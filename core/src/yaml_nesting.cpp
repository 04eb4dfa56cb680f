#include "homing/core/yaml_nesting.hpp"

#include <algorithm>

namespace homing::core {

std::optional<InputError> CheckYamlNesting(std::string_view text, const std::filesystem::path& file) {
  int depth = 0, line = 1, column = 0;
  bool quoted = false, comment = false, line_start = true;
  int lead = 0;
  for (char c : text) {
    ++column;
    if (c == '\n') {
      ++line, column = 0, comment = false, quoted = false, line_start = true, lead = 0;
      continue;
    }
    if (line_start) {
      if (c == ' ' || c == '-') {
        if (++lead > 200) return InputError{file, line, column, "", "indented or nested over 200 columns"};
        continue;
      }
      line_start = false;
    }
    if (comment) continue;
    if (c == '"')
      quoted = !quoted;
    else if (!quoted && c == '#')
      comment = true;
    else if (!quoted && (c == '[' || c == '{') && ++depth > 32)
      return InputError{file, line, column, "", "brackets nested deeper than 32"};
    else if (!quoted && (c == ']' || c == '}'))
      depth = std::max(0, depth - 1);
  }
  return std::nullopt;
}

}  // namespace homing::core
