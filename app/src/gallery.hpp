#pragma once
// `homing gallery`: the satellite mock-up rendered at far (1.56 m), mid (0.62 m) and near
// (0.135 m from the docking face) distance, under low light, and with its wings edge-on,
// each also with the visible edges of the line model in use drawn over it (seed 004
// Fig. 6 and 8). PNG files, written atomically.
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

namespace homing::app {

std::expected<std::vector<std::filesystem::path>, std::string> WriteGallery(const std::filesystem::path& out_dir);

}  // namespace homing::app
