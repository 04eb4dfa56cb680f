#pragma once
// `homing validate FILE...`: one checker for every input file homing reads, chosen by its
// extension and content: scenarios and campaigns (YAML with `kind` / `campaign`), .cao
// line models, camera files (OpenCV / ROS YAML, ViSP or OpenCV XML, JPL CAHV/CAHVOR/
// CAHVORE/.cmod), pose files (.pos / .pose: ViSP's t and theta-u, or a matrix) and meshes
// (.obj, .ply, .stl, .dae, .fbx, .gltf, .glb, .3ds: what assimp reads).
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "homing/core/input_error.hpp"

namespace homing::app {

// What the file is when it checks out ("scenario (open_loop)", "campaign of 200 runs",
// ".cao line model: 24 lines", ...), else every problem found, each at file:line:column:
// field (a scenario: every bad field and every file it names, CheckScenarioFile).
std::expected<std::string, std::vector<core::InputError>> ValidateFile(const std::filesystem::path& file);

}  // namespace homing::app
