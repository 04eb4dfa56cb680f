#include "homing/models/terrain.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace homing::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double HashUnit(std::int64_t x, std::int64_t y, std::uint64_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^ seed * 0x165667B19E3779F9ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return (h >> 11) * (2.0 / 9007199254740992.0) - 1.0;  // [-1, 1)
}

// Smooth 2-D value noise in [-1, 1].
double ValueNoise2(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double a = HashUnit(ix, iy, seed), b = HashUnit(ix + 1, iy, seed);
  const double c = HashUnit(ix, iy + 1, seed), d = HashUnit(ix + 1, iy + 1, seed);
  return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}

}  // namespace

std::expected<TerrainType, std::string> ParseTerrainType(const std::string& name) {
  if (name == "flat") return TerrainType::kFlat;
  if (name == "shallow_incline") return TerrainType::kShallowIncline;
  if (name == "steep_incline") return TerrainType::kSteepIncline;
  if (name == "oblique_path") return TerrainType::kObliquePath;
  return std::unexpected(
      fmt::format("unknown terrain '{}' (one of: flat, shallow_incline, steep_incline, oblique_path)", name));
}

std::string_view ToString(TerrainType type) {
  switch (type) {
    case TerrainType::kFlat:
      return "flat";
    case TerrainType::kShallowIncline:
      return "shallow_incline";
    case TerrainType::kSteepIncline:
      return "steep_incline";
    case TerrainType::kObliquePath:
      return "oblique_path";
  }
  return "unknown";
}

std::expected<void, core::InputError> TerrainParams::Validate() const {
  if (!(size_m > 1.0 && size_m <= 500.0))
    return std::unexpected(core::FieldError("size_m", fmt::format("must be in (1, 500] (got {})", size_m)));
  if (!(cell_m > 0.005 && size_m / cell_m <= 4000.0)) {
    return std::unexpected(
        core::FieldError("cell_m", fmt::format("must be > 0.005 and give at most 4000 cells a side (got {})", cell_m)));
  }
  if (!(slope_deg >= 0.0 && slope_deg < 45.0))
    return std::unexpected(core::FieldError("slope_deg", fmt::format("must be in [0, 45) (got {})", slope_deg)));
  if (!(undulation_m >= 0.0 && undulation_m < 2.0)) {
    return std::unexpected(core::FieldError("undulation_m", fmt::format("must be in [0, 2) (got {})", undulation_m)));
  }
  return {};
}

double TerrainParams::SlopeRad() const {
  if (slope_deg > 0.0) return slope_deg * kDeg;
  switch (type) {
    case TerrainType::kFlat:
      return 0.0;
    case TerrainType::kShallowIncline:
      return 8.0 * kDeg;  // seed 001 5.5: 6-10 deg
    case TerrainType::kSteepIncline:
      return 18.0 * kDeg;  // 15-20 deg
    case TerrainType::kObliquePath:
      return 12.0 * kDeg;
  }
  return 0.0;
}

double TerrainBaseHeight(const TerrainParams& p, double x_m, double y_m) {
  const double g = std::tan(p.SlopeRad());
  return p.type == TerrainType::kObliquePath ? g * y_m : g * x_m;
}

double TerrainHeight(const TerrainParams& p, double x_m, double y_m) {
  double h = 0.0, amp = 1.0, norm = 0.0, wavelength = 4.0;
  for (int k = 0; k < 4; ++k) {  // 4 m down to 0.5 m: the body feels these as pitch and roll
    h += amp * ValueNoise2(x_m / wavelength, y_m / wavelength, p.seed + 7 * k);
    norm += amp;
    amp *= 0.5;
    wavelength *= 0.5;
  }
  return TerrainBaseHeight(p, x_m, y_m) + p.undulation_m * h / norm;
}

TriangleMesh BuildTerrainMesh(const TerrainParams& p) {
  TriangleMesh mesh;
  const int n = static_cast<int>(std::ceil(p.size_m / p.cell_m));
  const double step = p.size_m / n, x0 = -0.5 * p.size_m;
  mesh.vertices.reserve(static_cast<std::size_t>(n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + i * step, y = x0 + j * step;
      mesh.vertices.emplace_back(float(x), float(y), float(TerrainHeight(p, x, y)));
    }
  }
  const int material = mesh.MaterialIndex("regolith"), part = mesh.PartIndex("terrain");
  mesh.materials[material] = DefaultMaterial("regolith");
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);  // counter-clockwise seen from above: normals up
      mesh.triangles.emplace_back(a, d, c);
    }
  }
  mesh.triangle_material.assign(mesh.triangles.size(), material);
  mesh.triangle_part.assign(mesh.triangles.size(), part);
  mesh.vertex_normals = AreaWeightedVertexNormals(mesh);  // natural surfaces show no facets
  return mesh;
}

TriangleMesh BuildRockMesh(const RockParams& p) {
  // Icosahedron, subdivided and pushed to the unit sphere.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<core::Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                               {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& x : v) x.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < p.subdivisions; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.insert(next.end(), {{tri[0], a, c}, {tri[1], b, a}, {tri[2], c, b}, {a, b, c}});
    }
    f = std::move(next);
  }
  TriangleMesh mesh;
  for (const auto& u : v) {  // radial bumps: 3-D value noise via two 2-D lookups of the direction
    const double bump = 0.6 * ValueNoise2(2.0 * u.x() + 5.0, 2.0 * u.y() + 3.0 * u.z(), p.seed) +
                        0.4 * ValueNoise2(5.0 * u.y() + 1.0, 5.0 * u.z() - 2.0 * u.x(), p.seed + 11);
    const core::Vec3 q = u.cwiseProduct(p.radii_m) * (1.0 + p.bumpiness * bump);
    mesh.vertices.emplace_back(q.cast<float>());
  }
  mesh.triangles = std::move(f);
  const int material = mesh.MaterialIndex("rock"), part = mesh.PartIndex("rock");
  mesh.materials[material] = DefaultMaterial("rock");
  mesh.materials[material].albedo = 0.3f;
  mesh.materials[material].texture_seed = 1;
  mesh.triangle_material.assign(mesh.triangles.size(), material);
  mesh.triangle_part.assign(mesh.triangles.size(), part);
  mesh.vertex_normals = AreaWeightedVertexNormals(mesh);  // natural surfaces show no facets
  return mesh;
}

}  // namespace homing::models
