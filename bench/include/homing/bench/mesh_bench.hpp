#pragma once
// `homing bench mesh`: how long a CAD-sized mesh takes from its file to a tracker ready for
// its first frame, on one core: the file read (assimp), the crease edges and each band's
// detail (models/mesh_edges.hpp), the ray-cast scene and the tracker. The mesh is a
// generated satellite with 10^6 triangles of models::ScatteredBoxes over its span (every
// one on a crease: the worst case for the edge search), written as binary STL and as OBJ,
// the formats CAD tools export.
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

struct MeshBenchOptions {
  int boxes = 83334;  // twelve triangles a box: 1 000 008 besides the satellite's
  int repeats = 3;    // loads per format (the median is reported, and every one)
};

std::expected<std::string, core::Error> RunMeshBench(const std::filesystem::path& out_dir,
                                                     const MeshBenchOptions& options = {});

}  // namespace homing::bench
