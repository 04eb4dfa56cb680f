#pragma once
// `homing validate FILE...`: one checker for every input file homing reads, chosen by its
// extension and content: scenarios and campaigns (YAML with `kind` / `campaign`), .cao
// line models, camera files (OpenCV / ROS YAML, ViSP or OpenCV XML, JPL CAHV/CAHVOR/
// CAHVORE/.cmod) and pose files (.pos / .pose: ViSP's t and theta-u, or a matrix).
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/input_error.hpp"

namespace homing::scenarios {

// What the file is when it checks out ("scenario (open_loop)", "campaign of 200 runs",
// ".cao line model: 24 lines", ...), else its first error at file:line:column: field.
std::expected<std::string, core::InputError> ValidateFile(const std::filesystem::path& file);

}  // namespace homing::scenarios
