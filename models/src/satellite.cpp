#include "homing/models/satellite.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace homing::models {
namespace {

using core::Mat3;
using core::SE3;
using core::Vec3;

constexpr double kYokeHalfWidth = 0.002;  // the yoke beam's cross-section, mock-up metres
constexpr double kYokeHalfThickness = 0.0008;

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

SE3 WingPose(const SatelliteParams& p, int side) {
  // Wing frame: origin at the root on the bus face, y outward, rotated about y by the wing angle.
  return SE3(core::ExpSO3(Vec3(0, p.wing_angle_rad, 0)), Vec3(0, side * p.bus_size_m.y() / 2, 0));
}

double PanelStart(const SatelliteParams& p, int k) { return p.yoke_length_m + k * (p.panel_length_m + p.panel_gap_m); }

SE3 ReflectorPose(const SatelliteParams& p, int k) {
  const int side = k < 2 ? 1 : -1;
  const double z = (k % 2 == 0 ? 0.22 : -0.22) * p.bus_size_m.z();
  const Mat3 R = core::ExpSO3(Vec3(0, side * p.reflector_tilt_rad, 0));
  return SE3(R, Vec3(side * (p.bus_size_m.x() / 2 + 0.6 * p.reflector_diameter_m / 2 + 0.004), 0, z));
}

// Adds a rectangle face (4 points, counter-clockwise seen from +z of the pose).
void AddRectFace(LineModel& m, const SE3& pose, double x0, double x1, double y0, double y1, double z,
                 const std::string& name) {
  const int b = static_cast<int>(m.points.size());
  for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) m.points.push_back(pose * Vec3(x, y, z));
  m.faces.push_back({{b, b + 1, b + 2, b + 3}, name, {}});
}

void AddBusBox(LineModel& m, const SatelliteParams& p) {
  const Vec3 h = p.bus_size_m / 2;
  const int b = static_cast<int>(m.points.size());
  for (int i = 0; i < 8; ++i)
    m.points.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
  // Outward counter-clockwise faces of the box (bit 0: x, bit 1: y, bit 2: z).
  const int faces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  const char* names[6] = {"bus_+x", "bus_-x", "bus_+y", "bus_-y", "bus_+z", "bus_-z"};
  for (int f = 0; f < 6; ++f)
    m.faces.push_back({{b + faces[f][0], b + faces[f][1], b + faces[f][2], b + faces[f][3]}, names[f], {}});
}

void AddCircle(LineModel& m, const SE3& pose, double radius, const std::string& name) {
  const int b = static_cast<int>(m.points.size());
  m.points.push_back(pose * Vec3::Zero());
  m.points.push_back(pose * Vec3(radius, 0, 0));
  m.points.push_back(pose * Vec3(0, radius, 0));
  m.circles.push_back({b, b + 1, b + 2, radius, name, {}});
}

void AddWingOutlines(LineModel& m, const SatelliteParams& p, bool per_panel) {
  for (int side : {1, -1}) {
    const SE3 w = WingPose(p, side);
    const double z = p.panel_thickness_m / 2;
    const double x = p.panel_width_m / 2;
    const char* wing = side > 0 ? "wing_+y" : "wing_-y";
    if (per_panel) {
      for (int k = 0; k < p.panels_per_wing; ++k) {
        const double y0 = PanelStart(p, k), y1 = y0 + p.panel_length_m;
        AddRectFace(m, w, -x, x, side * y0, side * y1, z, fmt::format("{}_panel_{}", wing, k));
      }
    } else {
      const double y1 = PanelStart(p, p.panels_per_wing - 1) + p.panel_length_m;
      AddRectFace(m, w, -x, x, side * p.yoke_length_m, side * y1, z, wing);
    }
    if (side < 0) {  // keep faces counter-clockwise from +z on the -y wing
      for (std::size_t f = m.faces.size() - (per_panel ? p.panels_per_wing : 1); f < m.faces.size(); ++f) {
        std::reverse(m.faces[f].points.begin(), m.faces[f].points.end());
      }
    }
  }
}

// The rims of the four antenna dishes: white against space, the sharpest edges of the
// central module, and off the bus's axis, so they fix the rotation about the wings' axis
// that the wings (a flat strip along it) and the bus front cannot.
void AddReflectorRims(LineModel& m, const SatelliteParams& p) {
  for (int k = 0; k < 4; ++k) {
    const SE3 pose = ReflectorPose(p, k) * SE3(core::Mat3::Identity(), Vec3(0, 0, p.reflector_depth_m));
    AddCircle(m, pose, p.reflector_diameter_m / 2, fmt::format("reflector_{}", k));
  }
}

void AddNearDetails(LineModel& m, const SatelliteParams& p) {
  const double top = p.bus_size_m.z() / 2;
  AddCircle(m, SE3(core::Mat3::Identity(), Vec3(0, 0, top + p.ring_height_m)), p.ring_outer_radius_m,
            "docking_ring_outer");
  AddCircle(m, SE3(core::Mat3::Identity(), Vec3(0, 0, top + p.ring_height_m)), p.ring_inner_radius_m,
            "docking_ring_inner");
  AddReflectorRims(m, p);
  for (int side : {1, -1}) {
    // The yoke beam's two long top edges (what the camera sees from the approach side),
    // not its axis, which no image edge marks.
    const SE3 w = WingPose(p, side);
    for (double x : {-kYokeHalfWidth, kYokeHalfWidth}) {
      const int b = static_cast<int>(m.points.size());
      m.points.push_back(w * Vec3(x, 0, kYokeHalfThickness));
      m.points.push_back(w * Vec3(x, side * p.yoke_length_m, kYokeHalfThickness));
      m.lines.push_back({b, b + 1, fmt::format("yoke_{}y_{}", side > 0 ? "+" : "-", x > 0 ? "+x" : "-x"), {}});
    }
  }
}

}  // namespace

TriangleMesh BuildSatelliteMesh(const SatelliteParams& p) {
  TriangleMesh m;
  const Vec3 h = p.bus_size_m / 2;
  // MLI blankets on the +-x, +-z faces, radiators (white) on the north/south +-y faces.
  AddBox(m, SE3(), h, {"mli_gold", "mli_gold", "white_radiator", "white_radiator", "mli_silver", "mli_gold"}, "bus");
  AddRing(m, SE3(core::Mat3::Identity(), Vec3(0, 0, h.z())), p.ring_inner_radius_m, p.ring_outer_radius_m,
          p.ring_height_m, p.segments, "metal_ring", "docking_ring");
  for (int side : {1, -1}) {
    const SE3 w = WingPose(p, side);
    const std::string wing = side > 0 ? "wing_+y" : "wing_-y";
    AddBox(m, w * SE3(core::Mat3::Identity(), Vec3(0, side * p.yoke_length_m / 2, 0)),
           Vec3(kYokeHalfWidth, p.yoke_length_m / 2, kYokeHalfThickness), "metal_yoke", wing + "_yoke");
    for (int k = 0; k < p.panels_per_wing; ++k) {
      const double yc = PanelStart(p, k) + p.panel_length_m / 2;
      AddBox(m, w * SE3(core::Mat3::Identity(), Vec3(0, side * yc, 0)),
             Vec3(p.panel_width_m / 2, p.panel_length_m / 2, p.panel_thickness_m / 2),
             {"black_panel_edge", "black_panel_edge", "black_panel_edge", "black_panel_edge", "solar_cell",
              "white_panel_back"},
             fmt::format("{}_panel_{}", wing, k));
    }
  }
  for (int k = 0; k < 4; ++k) {
    const SE3 pose = ReflectorPose(p, k);
    AddDish(m, pose, p.reflector_diameter_m / 2, p.reflector_depth_m, p.segments, "white_reflector",
            fmt::format("reflector_{}", k));
    // Boom from the bus face to the back of the dish.
    const int side = k < 2 ? 1 : -1;
    const double x0 = side * h.x(), x1 = pose.translation().x();
    AddBox(m, SE3(core::Mat3::Identity(), Vec3(0.5 * (x0 + x1), 0, pose.translation().z())),
           Vec3(0.5 * std::abs(x1 - x0), 0.0015, 0.0015), "metal_boom", fmt::format("reflector_{}_boom", k));
  }
  return m;
}

std::expected<RayScene, std::string> BuildSatelliteScene(const SatelliteParams& p, const core::SE3& wMo) {
  auto scene = RayScene::Create();
  if (!scene) return std::unexpected(scene.error());
  if (auto ok = scene->AddObject(std::make_shared<const TriangleMesh>(BuildSatelliteMesh(p)), wMo); !ok) {
    return std::unexpected(ok.error());
  }
  scene->Commit();
  return scene;
}

LineModel BuildSatelliteFarModel(const SatelliteParams& p) {
  LineModel m;
  AddBusBox(m, p);
  AddWingOutlines(m, p, false);
  AddReflectorRims(m, p);
  return m;
}

LineModel BuildSatelliteNearModel(const SatelliteParams& p) {
  LineModel m;
  AddBusBox(m, p);
  AddNearDetails(m, p);
  return m;
}

LineModel BuildSatelliteDetailedModel(const SatelliteParams& p) {
  LineModel m;
  AddBusBox(m, p);
  AddWingOutlines(m, p, true);
  AddNearDetails(m, p);
  return m;
}

TriangleMesh BuildCubeMesh(double side_m) {
  TriangleMesh m;
  AddBox(m, SE3(core::Mat3::Identity(), Vec3::Constant(side_m / 2)), Vec3::Constant(side_m / 2), "white_paint", "cube");
  return m;
}

}  // namespace homing::models
