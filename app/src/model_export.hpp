#pragma once
// `homing models --out DIR`: writes the parametric mock-up as OBJ+MTL and its far, near
// and detailed .cao line models, the same for the relay satellite and its edge-on-wing
// variant (the second target), plus ViSP's cube as a small example. The copies in
// models/data/ were written this way; a test checks they are still what the code makes.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

namespace homing::app {

std::expected<std::vector<std::filesystem::path>, std::string> ExportModels(const std::filesystem::path& out_dir);

// `homing models --generate-satellite SEED --out DIR`: the generated satellite of that seed
// (models/satellite_generator.hpp) as DIR/satellite_SEED.obj with its .mtl, nothing else.
std::expected<std::vector<std::filesystem::path>, std::string> ExportGeneratedSatellite(
    std::uint64_t seed, const std::filesystem::path& out_dir);

}  // namespace homing::app
