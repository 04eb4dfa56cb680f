#pragma once
// Pose files: a ViSP pose vector (.pos: tx ty tz then theta-u, six numbers, ViSP's
// vpPoseVector) or a homogeneous matrix (sixteen numbers row by row, or twelve for its
// top 3 x 4). Whitespace or commas separate the numbers; '#' starts a comment. What the
// file holds is decided by how many numbers it has, so `cMo.pos` and `cMo.txt` both work.
#include <expected>
#include <filesystem>
#include <string_view>

#include "homing/core/input_error.hpp"
#include "homing/core/se3.hpp"

namespace homing::core {

std::expected<SE3, InputError> ReadPoseFile(const std::filesystem::path& path);
std::expected<SE3, InputError> ParsePose(std::string_view text, const std::filesystem::path& name);

}  // namespace homing::core
