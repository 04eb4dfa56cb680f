#include "homing/models/relay_satellite.hpp"

#include <fmt/format.h>

#include "homing/models/mesh_primitives.hpp"

namespace homing::models {
namespace {

using core::Mat3;
using core::SE3;
using core::Vec3;

SE3 At(const Vec3& t) { return SE3(Mat3::Identity(), t); }

double PanelStartX(const RelaySatelliteParams& p, int k) {
  return p.bus_size_m.x() / 2 + p.yoke_length_m + k * (p.panel_length_m + p.panel_gap_m);
}

SE3 WingPose(const RelaySatelliteParams& p) { return SE3(core::ExpSO3(Vec3(p.wing_angle_rad, 0, 0)), Vec3::Zero()); }

SE3 ReflectorPose(const RelaySatelliteParams& p) {
  const double r = p.reflector_diameter_m / 2;
  return SE3(core::ExpSO3(Vec3(0, -p.reflector_tilt_rad, 0)), Vec3(-(p.bus_size_m.x() / 2 + 1.05 * r), 0, 0.004));
}

Vec3 MastHalf(const RelaySatelliteParams& p) { return {p.mast_half_width_m, p.mast_length_m / 2, p.mast_half_width_m}; }
Vec3 MastCentre(const RelaySatelliteParams& p) { return {0, -(p.bus_size_m.y() + p.mast_length_m) / 2, 0}; }
Vec3 TipCentre(const RelaySatelliteParams& p) {
  return {0, -(p.bus_size_m.y() / 2 + p.mast_length_m + p.tip_half_size_m), 0};
}

void AddReflectorRim(LineModel& m, const RelaySatelliteParams& p) {
  AddCircle(m, ReflectorPose(p) * At(Vec3(0, 0, p.reflector_depth_m)), p.reflector_diameter_m / 2, "reflector_rim");
}

void AddWingOutline(LineModel& m, const RelaySatelliteParams& p, bool per_panel) {
  const double z = p.panel_thickness_m / 2, y = p.panel_width_m / 2;
  if (!per_panel) {
    const double x1 = PanelStartX(p, p.panels - 1) + p.panel_length_m;
    AddRectFace(m, WingPose(p), PanelStartX(p, 0), x1, -y, y, z, "wing");
    return;
  }
  for (int k = 0; k < p.panels; ++k)
    AddRectFace(m, WingPose(p), PanelStartX(p, k), PanelStartX(p, k) + p.panel_length_m, -y, y, z,
                fmt::format("wing_panel_{}", k));
}

void AddNearDetails(LineModel& m, const RelaySatelliteParams& p) {
  const SE3 ring_top = At(Vec3(0, 0, p.bus_size_m.z() / 2 + p.ring_height_m));
  AddCircle(m, ring_top, p.ring_outer_radius_m, "docking_ring_outer");
  AddCircle(m, ring_top, p.ring_inner_radius_m, "docking_ring_inner");
  AddReflectorRim(m, p);
  // The mast's two top edges seen from the approach side, and the tip box.
  const Vec3 c = MastCentre(p), h = MastHalf(p);
  for (double x : {-h.x(), h.x()}) {
    const int b = static_cast<int>(m.points.size());
    m.points.emplace_back(x, c.y() + h.y(), h.z());
    m.points.emplace_back(x, c.y() - h.y(), h.z());
    m.lines.push_back({b, b + 1, x > 0 ? "mast_+x" : "mast_-x", {}});
  }
  AddBoxFaces(m, At(TipCentre(p)), Vec3::Constant(p.tip_half_size_m), "mast_tip");
}

}  // namespace

TriangleMesh BuildRelaySatelliteMesh(const RelaySatelliteParams& p) {
  TriangleMesh m;
  const Vec3 h = p.bus_size_m / 2;
  // Radiators on +-y (north/south), blankets elsewhere; a silver approach face.
  AddBox(m, SE3(), h, {"mli_gold", "mli_gold", "white_radiator", "white_radiator", "mli_silver", "mli_gold"}, "bus");
  AddRing(m, At(Vec3(0, 0, h.z())), p.ring_inner_radius_m, p.ring_outer_radius_m, p.ring_height_m, p.segments,
          "metal_ring", "docking_ring");
  const SE3 wing = WingPose(p);
  AddBox(m, wing * At(Vec3(h.x() + p.yoke_length_m / 2, 0, 0)), Vec3(p.yoke_length_m / 2, 0.002, 0.0008), "metal_yoke",
         "wing_yoke");
  for (int k = 0; k < p.panels; ++k) {
    AddBox(m, wing * At(Vec3(PanelStartX(p, k) + p.panel_length_m / 2, 0, 0)),
           Vec3(p.panel_length_m / 2, p.panel_width_m / 2, p.panel_thickness_m / 2),
           {"black_panel_edge", "black_panel_edge", "black_panel_edge", "black_panel_edge", "solar_cell",
            "white_panel_back"},
           fmt::format("wing_panel_{}", k));
  }
  const SE3 dish = ReflectorPose(p);
  AddDish(m, dish, p.reflector_diameter_m / 2, p.reflector_depth_m, p.segments, "white_reflector", "reflector");
  const double x0 = -h.x(), x1 = dish.translation().x();
  AddBox(m, At(Vec3(0.5 * (x0 + x1), 0, dish.translation().z())), Vec3(0.5 * std::abs(x1 - x0), 0.0018, 0.0018),
         "metal_boom", "reflector_boom");
  AddBox(m, At(MastCentre(p)), MastHalf(p), "metal_mast", "mast");
  AddBox(m, At(TipCentre(p)), Vec3::Constant(p.tip_half_size_m), "white_sensor", "mast_tip");
  return m;
}

LineModel BuildRelayFarModel(const RelaySatelliteParams& p) {
  LineModel m;
  AddBoxFaces(m, SE3(), p.bus_size_m / 2, "bus");
  AddWingOutline(m, p, false);
  AddReflectorRim(m, p);
  return m;
}

LineModel BuildRelayNearModel(const RelaySatelliteParams& p) {
  LineModel m;
  AddBoxFaces(m, SE3(), p.bus_size_m / 2, "bus");
  AddNearDetails(m, p);
  return m;
}

LineModel BuildRelayDetailedModel(const RelaySatelliteParams& p) {
  LineModel m = BuildRelayNearModel(p);
  AddWingOutline(m, p, true);
  return m;
}

}  // namespace homing::models
