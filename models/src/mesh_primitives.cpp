#include "homing/models/mesh_primitives.hpp"

#include <cmath>
#include <numbers>

#include "homing/core/so3.hpp"

namespace homing::models {

using core::SE3;
using core::Vec3;

// Box centred at the pose origin; faces get materials by the direction of their normal
// (index 0..5 = +x, -x, +y, -y, +z, -z).
void AddBox(TriangleMesh& m, const SE3& pose, const Vec3& half, const std::array<std::string, 6>& materials,
            const std::string& part) {
  const int pi = m.PartIndex(part);
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      const int face = 2 * axis + (sign > 0 ? 0 : 1);
      const int mi = m.MaterialIndex(materials[face]);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = static_cast<int>(m.vertices.size());
      for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        Vec3 c = Vec3::Zero();
        c[axis] = sign * half[axis];
        c[u] = a * half[u];
        c[v] = b * half[v];
        m.vertices.push_back((pose * c).cast<float>());
      }
      // Counter-clockwise seen from outside.
      if (sign > 0) {
        m.triangles.emplace_back(base, base + 1, base + 2), m.triangles.emplace_back(base, base + 2, base + 3);
      } else {
        m.triangles.emplace_back(base, base + 2, base + 1), m.triangles.emplace_back(base, base + 3, base + 2);
      }
      for (int k = 0; k < 2; ++k) m.triangle_material.push_back(mi), m.triangle_part.push_back(pi);
    }
  }
}

TriangleMesh ScatteredBoxes(int count, double spacing_m, const Vec3& half) {
  TriangleMesh mesh;
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count)) - 1e-9));
  for (int n = 0; n < count; ++n) {
    const int i = n / (side * side), j = (n / side) % side, k = n % side;
    const Vec3 axis(std::sin(n * 1.3), std::cos(n * 0.7), 0.5 + 0.4 * std::sin(n * 2.9));
    const SE3 pose(core::ExpSO3(axis.normalized() * (0.3 + 0.5 * std::abs(std::sin(n * 0.37)))),
                   spacing_m * Vec3(i, j, k));
    AddBox(mesh, pose, half, "white", "bolt");
  }
  return mesh;
}

void AddBox(TriangleMesh& m, const SE3& pose, const Vec3& half, const std::string& material, const std::string& part) {
  AddBox(m, pose, half, {material, material, material, material, material, material}, part);
}

// Shallow paraboloid dish, axis +z of the pose, rim at z = depth, vertex at 0.
void AddDish(TriangleMesh& m, const SE3& pose, double radius, double depth, int segments, const std::string& material,
             const std::string& part) {
  const int pi = m.PartIndex(part), mi = m.MaterialIndex(material);
  const int rings = 6;
  const int centre = static_cast<int>(m.vertices.size());
  m.vertices.push_back((pose * Vec3::Zero()).cast<float>());
  for (int r = 1; r <= rings; ++r) {
    const double rr = radius * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * std::numbers::pi * s / segments;
      m.vertices.push_back(
          (pose * Vec3(rr * std::cos(a), rr * std::sin(a), depth * (rr / radius) * (rr / radius))).cast<float>());
    }
  }
  auto idx = [&](int r, int s) { return centre + 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    m.triangles.emplace_back(centre, idx(1, s), idx(1, s + 1));
    m.triangle_material.push_back(mi), m.triangle_part.push_back(pi);
    for (int r = 1; r < rings; ++r) {
      m.triangles.emplace_back(idx(r, s), idx(r + 1, s), idx(r + 1, s + 1));
      m.triangles.emplace_back(idx(r, s), idx(r + 1, s + 1), idx(r, s + 1));
      for (int k = 0; k < 2; ++k) m.triangle_material.push_back(mi), m.triangle_part.push_back(pi);
    }
  }
}

// Ring (thick tube) along +z of the pose from z = 0 to z = height.
void AddRing(TriangleMesh& m, const SE3& pose, double r_in, double r_out, double height, int segments,
             const std::string& material, const std::string& part) {
  const int pi = m.PartIndex(part), mi = m.MaterialIndex(material);
  const int base = static_cast<int>(m.vertices.size());
  for (int s = 0; s < segments; ++s) {
    const double a = 2 * std::numbers::pi * s / segments, c = std::cos(a), sn = std::sin(a);
    for (auto [r, z] : {std::pair{r_out, 0.0}, {r_out, height}, {r_in, height}, {r_in, 0.0}}) {
      m.vertices.push_back((pose * Vec3(r * c, r * sn, z)).cast<float>());
    }
  }
  for (int s = 0; s < segments; ++s) {
    const int a = base + 4 * s, b = base + 4 * ((s + 1) % segments);
    for (int k = 0; k < 4; ++k) {  // the four walls of the tube's cross-section
      const int k2 = (k + 1) % 4;
      m.triangles.emplace_back(a + k, b + k, b + k2);
      m.triangles.emplace_back(a + k, b + k2, a + k2);
      for (int t = 0; t < 2; ++t) m.triangle_material.push_back(mi), m.triangle_part.push_back(pi);
    }
  }
}

// Adds a rectangle face (4 points, counter-clockwise seen from +z of the pose).
void AddRectFace(LineModel& m, const SE3& pose, double x0, double x1, double y0, double y1, double z,
                 const std::string& name) {
  const int b = static_cast<int>(m.points.size());
  for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) m.points.push_back(pose * Vec3(x, y, z));
  m.faces.push_back({{b, b + 1, b + 2, b + 3}, name, {}});
}

void AddCylinderBetween(TriangleMesh& m, const Vec3& a, const Vec3& b, double radius, int segments,
                        const std::string& material, const std::string& part) {
  const Vec3 axis = (b - a).norm() > 1e-12 ? (b - a).normalized() : Vec3::UnitZ();
  const Vec3 helper = std::abs(axis.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 u = axis.cross(helper).normalized(), v = axis.cross(u);
  const int pi = m.PartIndex(part), mi = m.MaterialIndex(material);
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.push_back(a.cast<float>());  // cap centres
  m.vertices.push_back(b.cast<float>());
  for (int s = 0; s < segments; ++s) {
    const double t = 2 * std::numbers::pi * s / segments;
    const Vec3 r = radius * (std::cos(t) * u + std::sin(t) * v);
    m.vertices.push_back((a + r).cast<float>());
    m.vertices.push_back((b + r).cast<float>());
  }
  auto ring = [&](int s, int end) { return base + 2 + 2 * (s % segments) + end; };
  for (int s = 0; s < segments; ++s) {  // counter-clockwise seen from outside
    m.triangles.emplace_back(ring(s, 0), ring(s + 1, 0), ring(s + 1, 1));
    m.triangles.emplace_back(ring(s, 0), ring(s + 1, 1), ring(s, 1));
    m.triangles.emplace_back(base, ring(s + 1, 0), ring(s, 0));
    m.triangles.emplace_back(base + 1, ring(s, 1), ring(s + 1, 1));
    for (int k = 0; k < 4; ++k) m.triangle_material.push_back(mi), m.triangle_part.push_back(pi);
  }
}

void AddBoxFaces(LineModel& m, const SE3& pose, const Vec3& half, const std::string& prefix) {
  const int b = static_cast<int>(m.points.size());
  for (int i = 0; i < 8; ++i)
    m.points.push_back(pose *
                       Vec3(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(), i & 4 ? half.z() : -half.z()));
  // Outward counter-clockwise faces of the box (bit 0: x, bit 1: y, bit 2: z).
  const int faces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  const char* names[6] = {"_+x", "_-x", "_+y", "_-y", "_+z", "_-z"};
  for (int f = 0; f < 6; ++f)
    m.faces.push_back({{b + faces[f][0], b + faces[f][1], b + faces[f][2], b + faces[f][3]}, prefix + names[f], {}});
}

void AddCircle(LineModel& m, const SE3& pose, double radius, const std::string& name) {
  const int b = static_cast<int>(m.points.size());
  m.points.push_back(pose * Vec3::Zero());
  m.points.push_back(pose * Vec3(radius, 0, 0));
  m.points.push_back(pose * Vec3(0, radius, 0));
  m.circles.push_back({b, b + 1, b + 2, radius, name, {}});
}

}  // namespace homing::models
