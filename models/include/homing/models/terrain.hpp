#pragma once
// The rover world's geometry (seed 001 section 5.5's four terrain types, seed 001 5.1's
// large rock): a procedural heightfield terrain and rock meshes. Frames: the site frame
// s, x north-ish along the traverse, y left, z up; the terrain's heights are z(x, y).
// The look (albedo texture, relief) is the regolith material's, in the renderer.
#include <cstdint>
#include <expected>
#include <string>

#include "homing/core/input_error.hpp"
#include "homing/core/types.hpp"
#include "homing/models/mesh.hpp"

namespace homing::models {

enum class TerrainType { kFlat, kShallowIncline, kSteepIncline, kObliquePath };
std::expected<TerrainType, std::string> ParseTerrainType(const std::string& name);
std::string_view ToString(TerrainType type);

struct TerrainParams {
  TerrainType type = TerrainType::kFlat;
  double size_m = 30.0;        // square, centred on the site origin
  double cell_m = 0.10;        // grid spacing
  double slope_deg = 0.0;      // 0: the type's default (shallow 8, steep 18, oblique 12)
  double undulation_m = 0.05;  // amplitude of the multi-octave height noise
  std::uint64_t seed = 1;

  std::expected<void, core::InputError> Validate() const;
  double SlopeRad() const;
};

// The plane the terrain undulates about: inclines rise along +x (uphill ahead); the
// oblique path's slope rises along +y, so a traverse along x crosses it sideways.
double TerrainBaseHeight(const TerrainParams& p, double x_m, double y_m);
double TerrainHeight(const TerrainParams& p, double x_m, double y_m);

// A grid mesh of TerrainHeight, material "regolith", part "terrain".
TriangleMesh BuildTerrainMesh(const TerrainParams& p);

struct RockParams {
  core::Vec3 radii_m{0.4, 0.35, 0.3};  // ellipsoid semi-axes before the bumps
  double bumpiness = 0.18;             // radial noise, fraction of the radius
  int subdivisions = 4;                // icosphere level (4: 5120 triangles)
  std::uint64_t seed = 1;
};

// A bumpy ellipsoid rock in its own frame (origin at its centre), material "rock",
// part "rock".
TriangleMesh BuildRockMesh(const RockParams& p);

}  // namespace homing::models
