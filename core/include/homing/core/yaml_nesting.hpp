#pragma once
// Deep nesting overflows yaml-cpp's recursive parser before any check can run: every YAML
// text homing parses (scenarios, Kalibr files) is bounded first.
#include <filesystem>
#include <optional>
#include <string_view>

#include "homing/core/input_error.hpp"

namespace homing::core {

// Flow brackets nested deeper than 32, or block indentation ("- - - -" included) over 200
// columns: the error at its line and column; nothing where the text is within both.
std::optional<InputError> CheckYamlNesting(std::string_view text, const std::filesystem::path& file);

}  // namespace homing::core
