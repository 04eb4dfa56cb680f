#include "homing/models/satellite_generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "homing/models/mesh_primitives.hpp"

namespace homing::models {
namespace {

using core::Mat3;
using core::SE3;
using core::Vec3;
using Rng = std::mt19937_64;

constexpr double kPanelGapM = 0.0015;
constexpr double kPanelThicknessM = 0.0006;

double U(Rng& r, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(r); }
int I(Rng& r, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(r); }

struct Bus {
  BusShape shape = BusShape::kBox;
  Vec3 half = Vec3::Zero();
  double HalfAlong(const Vec3& dir) const { return std::abs(dir.dot(half)); }
};

void AddBus(TriangleMesh& m, const Bus& b, Rng& r) {
  if (b.shape == BusShape::kBox) {
    AddBox(m, SE3(), b.half, {"mli_gold", "mli_gold", "white_radiator", "white_radiator", "mli_silver", "mli_gold"},
           "bus");
    return;
  }
  const int segments = b.shape == BusShape::kHexagonalPrism ? 6 : b.shape == BusShape::kOctagonalPrism ? 8 : 40;
  AddCylinderBetween(m, Vec3(0, 0, -b.half.z()), Vec3(0, 0, b.half.z()), b.half.x(), segments,
                     I(r, 0, 1) ? "mli_gold" : "mli_silver", "bus");
}

struct Wing {
  Vec3 dir = Vec3::UnitY();  // from the bus side outward
  int panels = 1;
  double panel_length_m = 0.05, panel_width_m = 0.05, yoke_length_m = 0.02, angle_rad = 0.0;
};

// The wing's frame at its root: y along the wing, the cells facing z before the wing's turn
// about y.
SE3 WingRoot(const Bus& bus, const Wing& w) {
  const Vec3 x = w.dir.cross(Vec3::UnitZ()).normalized();
  Mat3 L;
  L << x, w.dir, x.cross(w.dir);
  const Mat3 R = L * Eigen::AngleAxisd(w.angle_rad, Vec3::UnitY()).toRotationMatrix();
  return SE3(R, w.dir * bus.HalfAlong(w.dir));
}

void AddWing(TriangleMesh& m, const Bus& bus, const Wing& w, int index) {
  const SE3 root = WingRoot(bus, w);
  const std::string name = fmt::format("wing_{}", index);
  AddBox(m, root * SE3(Mat3::Identity(), Vec3(0, w.yoke_length_m / 2, 0)), Vec3(0.002, w.yoke_length_m / 2, 0.0008),
         "metal_yoke", name + "_yoke");
  for (int k = 0; k < w.panels; ++k) {
    const double y = w.yoke_length_m + kPanelGapM + k * (w.panel_length_m + kPanelGapM) + w.panel_length_m / 2;
    AddBox(m, root * SE3(Mat3::Identity(), Vec3(0, y, 0)),
           Vec3(w.panel_width_m / 2, w.panel_length_m / 2, kPanelThicknessM / 2),
           {"black_panel_edge", "black_panel_edge", "black_panel_edge", "black_panel_edge", "solar_cell",
            "white_panel_back"},
           fmt::format("{}_panel_{}", name, k));
  }
}

// A wing reaching length_m from the bus side: the yoke, then panels that fill the rest.
Wing DrawWing(Rng& r, const Vec3& dir, double length_m, double width_m, double angle_rad) {
  Wing w;
  w.dir = dir, w.panel_width_m = width_m, w.angle_rad = angle_rad;
  w.yoke_length_m = std::min(U(r, 0.01, 0.04), 0.3 * length_m);
  const double panels_m = length_m - w.yoke_length_m;
  w.panels = std::clamp(I(r, 1, 6), static_cast<int>(std::ceil(panels_m / 0.12)), 6);
  w.panels = std::max(1, std::min(w.panels, static_cast<int>(panels_m / 0.02)));
  w.panel_length_m = std::max(0.01, (panels_m - w.panels * kPanelGapM) / w.panels);
  return w;
}

// Zero to four wings: none, one (+y), a pair (+-y), a pair and one (+x), two pairs. The
// +-y wings carry the span; the +-x ones are shorter.
std::vector<Wing> DrawWings(Rng& r, const Bus& bus, double span_m) {
  static constexpr std::array<int, 20> kCounts{0, 0, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 3, 3, 4, 4, 4, 2};
  const int count = kCounts[static_cast<std::size_t>(I(r, 0, 19))];
  const double edge_on = std::numbers::pi / 2;
  const double angle = I(r, 0, 4) == 0 ? edge_on : U(r, 0.0, std::numbers::pi);
  const double width = U(r, 0.03, 0.06);
  const double y_length = (count == 1 ? span_m - 2 * bus.half.y() : span_m / 2 - bus.half.y());
  std::vector<Wing> wings;
  for (int k = 0; k < count; ++k) {
    static const std::array<Vec3, 4> kDirs{Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitX(), -Vec3::UnitX()};
    const Vec3& dir = kDirs[static_cast<std::size_t>(k)];
    const double length = k < 2 ? y_length : y_length * U(r, 0.3, 0.7);
    // A pair on one axis turns together (parallel panels, as a sun-tracking pair): the -y
    // wing's frame turns the other way about its own axis.
    const double turn = k == 0 ? angle : k == 1 ? -angle : U(r, 0.0, std::numbers::pi);
    wings.push_back(DrawWing(r, dir, length, width, turn));
  }
  return wings;
}

// Without wings, booms along +-y carry the span (a magnetometer at each end).
void AddSpanBooms(TriangleMesh& m, const Bus& bus, double span_m) {
  for (int side : {1, -1}) {
    const Vec3 a(0, side * bus.half.y(), 0), b(0, side * (span_m / 2 - 0.006), 0);
    AddCylinderBetween(m, a, b, 0.0015, 8, "metal_boom", fmt::format("boom_{}", side > 0 ? "+y" : "-y"));
    AddBox(m, SE3(Mat3::Identity(), Vec3(0, side * (span_m / 2 - 0.003), 0)), Vec3(0.004, 0.003, 0.004),
           "black_magnetometer", fmt::format("magnetometer_{}", side > 0 ? "+y" : "-y"));
  }
}

// A reflector on a boom from a +-x side, its axis tilted outward from +z.
void AddDishOnBoom(TriangleMesh& m, const Bus& bus, Rng& r, int side, int index) {
  const double radius = U(r, 0.01, 0.025), boom = U(r, 0.004, 0.02), tilt = U(r, 0.1, 0.6);
  const double z = U(r, -0.6, 0.6) * bus.half.z();
  const double x = side * (bus.half.x() + boom + radius * std::cos(tilt));
  const Mat3 R = Eigen::AngleAxisd(side * tilt, Vec3::UnitY()).toRotationMatrix();
  AddDish(m, SE3(R, Vec3(x, 0, z)), radius, 0.15 * radius, 32, "white_reflector", fmt::format("dish_{}", index));
  AddCylinderBetween(m, Vec3(side * bus.half.x(), 0, z), Vec3(x, 0, z), 0.0012, 8, "metal_boom",
                     fmt::format("dish_{}_boom", index));
}

// Whip antennas on the +z face, leaning outward, clear of the docking ring.
void AddAntenna(TriangleMesh& m, const Bus& bus, Rng& r, double ring_outer_m, int index) {
  const double a = U(r, 0.0, 2 * std::numbers::pi);
  const double rho = std::min(U(r, ring_outer_m + 0.004, ring_outer_m + 0.02), 0.9 * bus.half.x());
  const Vec3 base(rho * std::cos(a), rho * std::sin(a), bus.half.z());
  const Vec3 lean(std::cos(a), std::sin(a), 0.0);
  const Vec3 tip = base + U(r, 0.01, 0.03) * (Vec3::UnitZ() + U(r, 0.3, 1.0) * lean).normalized();
  AddCylinderBetween(m, base, tip, 0.0008, 6, "metal_antenna", fmt::format("antenna_{}", index));
}

void AddThruster(TriangleMesh& m, const Bus& bus, Rng& r, int index) {
  const double sx = index & 1 ? 1.0 : -1.0, sy = index & 2 ? 1.0 : -1.0;
  const double reach = bus.shape == BusShape::kBox ? 0.8 : 0.55;  // inside a prism's corners
  const Vec3 base(sx * reach * bus.half.x(), sy * reach * bus.half.y(), -bus.half.z());
  AddCylinderBetween(m, base, base - Vec3(0, 0, U(r, 0.003, 0.008)), U(r, 0.0015, 0.003), 12, "metal_thruster",
                     fmt::format("thruster_{}", index));
}

}  // namespace

std::string ToString(BusShape shape) {
  switch (shape) {
    case BusShape::kBox:
      return "box";
    case BusShape::kHexagonalPrism:
      return "hexagonal_prism";
    case BusShape::kOctagonalPrism:
      return "octagonal_prism";
    case BusShape::kCylinder:
      return "cylinder";
  }
  return "box";
}

namespace {

// Scales the mesh about its origin so that its span lies in [0.35, 0.8] m; the factor.
double FitSpan(TriangleMesh& m) {
  const double span = m.Bounds().sizes().maxCoeff();
  const double scale = std::clamp(span, 0.351, 0.799) / span;
  if (scale != 1.0)
    for (auto& v : m.vertices) v *= static_cast<float>(scale);
  return scale;
}

}  // namespace

GeneratedSatellite GenerateSatellite(std::uint64_t seed) {
  Rng r(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL);
  GeneratedSatellite out;
  SatelliteDesign& d = out.design;
  d.seed = seed;
  Bus bus;
  bus.shape = static_cast<BusShape>(I(r, 0, 3));
  const double hx = U(r, 0.018, 0.035);
  bus.half = Vec3(hx, bus.shape == BusShape::kBox ? U(r, 0.018, 0.035) : hx, U(r, 0.02, 0.045));
  const double span_m = U(r, 0.36, 0.78);
  TriangleMesh& m = out.mesh;
  AddBus(m, bus, r);
  const double ring_outer = std::min(U(r, 0.008, 0.016), 0.8 * std::min(bus.half.x(), bus.half.y()));
  AddRing(m, SE3(Mat3::Identity(), Vec3(0, 0, bus.half.z())), 0.82 * ring_outer, ring_outer, U(r, 0.003, 0.008), 40,
          "metal_ring", "docking_ring");
  d.adapter = I(r, 0, 1) == 1;
  if (d.adapter) {
    const double h = U(r, 0.004, 0.012), ro = 0.9 * std::min(bus.half.x(), bus.half.y());
    AddRing(m, SE3(Mat3::Identity(), Vec3(0, 0, -bus.half.z() - h)), 0.85 * ro, ro, h, 40, "metal_adapter", "adapter");
  }
  const std::vector<Wing> wings = DrawWings(r, bus, span_m);
  for (std::size_t k = 0; k < wings.size(); ++k) AddWing(m, bus, wings[k], static_cast<int>(k));
  if (wings.empty()) AddSpanBooms(m, bus, span_m);
  d.dishes = wings.size() >= 3 ? 0 : I(r, 0, 3);
  for (int k = 0; k < d.dishes; ++k) AddDishOnBoom(m, bus, r, k % 2 == 0 ? 1 : -1, k);
  d.antennas = I(r, 0, 3);
  for (int k = 0; k < d.antennas; ++k) AddAntenna(m, bus, r, ring_outer, k);
  d.thrusters = I(r, 0, 4);
  for (int k = 0; k < d.thrusters; ++k) AddThruster(m, bus, r, k);
  const double scale = FitSpan(m);
  d.span_m = m.Bounds().sizes().maxCoeff();
  d.bus = bus.shape;
  d.bus_half_x_m = scale * bus.half.x(), d.bus_half_y_m = scale * bus.half.y(), d.bus_half_z_m = scale * bus.half.z();
  d.wings = static_cast<int>(wings.size());
  d.panels_per_wing = wings.empty() ? 0 : wings.front().panels;
  d.wing_angle_deg = wings.empty() ? 0.0 : wings.front().angle_rad * 180.0 / std::numbers::pi;
  d.approach_face_z_m = m.Bounds().max().z();
  return out;
}

}  // namespace homing::models
