#pragma once
// Mesh files through assimp (glTF/GLB, OBJ+MTL, STL, PLY and the rest of assimp's
// importers) into homing's TriangleMesh, and an OBJ+MTL writer. Units: the file's
// numbers are taken as metres times `scale_to_m`; axes are kept as in the file (no
// up-axis conversion), so a model's frame is the file's frame.
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/input_error.hpp"
#include "homing/models/mesh.hpp"

namespace homing::models {

struct MeshLoadOptions {
  double scale_to_m = 1.0;  // e.g. 0.001 for a file in millimetres
};

// Each assimp mesh node becomes a part (named after its node or mesh); materials keep
// their names. Fails for a missing file, an import error, or a file with no triangles.
std::expected<TriangleMesh, core::InputError> LoadMesh(const std::filesystem::path& path,
                                                       const MeshLoadOptions& options = {});

// Writes path (.obj) and the .mtl beside it, one OBJ group per part and `usemtl` per
// material, both atomically.
std::expected<void, std::string> WriteObj(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace homing::models
