#include "homing/models/satellite.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "homing/models/mesh_primitives.hpp"

namespace homing::models {
namespace {

using core::Mat3;
using core::SE3;
using core::Vec3;

constexpr double kYokeHalfWidth = 0.002;  // the yoke beam's cross-section, mock-up metres
constexpr double kYokeHalfThickness = 0.0008;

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

void AddBusBox(LineModel& m, const SatelliteParams& p) { AddBoxFaces(m, SE3(), p.bus_size_m / 2, "bus"); }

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
