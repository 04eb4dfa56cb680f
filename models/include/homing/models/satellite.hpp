#pragma once
// A parametric telecom satellite in the Eurostar-3000 style at 1/50 scale, the stand-in
// for seed 004's Amazonas-2 mock-up (its section IV.A, Fig. 4): box bus under thermal
// blankets, four shallow antenna reflectors on booms on the +-x faces, two solar wings of
// several panels on yokes along +-y, and the launcher-adapter / docking ring on the +z
// approach face. Object frame: origin at the bus centre, +z out of the approach face.
// Lengths in metres at mock-up scale (see space_scaling.hpp for space units).
#include <expected>
#include <string>

#include "homing/models/line_model.hpp"
#include "homing/models/mesh.hpp"
#include "homing/models/ray_scene.hpp"

namespace homing::models {

struct SatelliteParams {
  core::Vec3 bus_size_m{0.048, 0.046, 0.090};  // E3000 bus ~2.4 x 2.3 x 4.5 m
  int panels_per_wing = 5;
  double panel_length_m = 0.045;      // along y
  double panel_width_m = 0.052;       // along x (E3000 panels ~2.6 m wide)
  double panel_thickness_m = 0.0006;  // a thin plate, as on the mock-up
  double panel_gap_m = 0.0015;
  double yoke_length_m = 0.035;
  double wing_angle_rad = 0.0;          // rotation of the wings about y (0: cells face +z)
  double reflector_diameter_m = 0.044;  // ~2.2 m
  double reflector_depth_m = 0.004;
  double reflector_tilt_rad = 0.35;     // outward tilt of the reflector axis from +z
  double ring_outer_radius_m = 0.0125;  // launcher adapter, ~1.2 m interface
  double ring_inner_radius_m = 0.0105;
  double ring_height_m = 0.005;
  int segments = 48;  // facets per circle

  // The docking-port axis point: centre of the ring's outer face.
  core::Vec3 DockingPort() const { return {0, 0, bus_size_m.z() / 2 + ring_height_m}; }
};

TriangleMesh BuildSatelliteMesh(const SatelliteParams& p);

// A committed ray scene holding the mock-up as object 0 at pose wMo.
std::expected<RayScene, std::string> BuildSatelliteScene(const SatelliteParams& p, const core::SE3& wMo = {});

// The three line models of the tracker (seed 004 section IV.A, Table I):
// far: bus outline and the two wing outlines (the sharp edges seen from afar);
// near: bus box, antenna rims, docking ring and yokes (what matters up close);
// detailed: the union with every panel outline (configuration C1's single model).
LineModel BuildSatelliteFarModel(const SatelliteParams& p);
LineModel BuildSatelliteNearModel(const SatelliteParams& p);
LineModel BuildSatelliteDetailedModel(const SatelliteParams& p);

// A cube of side `side_m` with one corner at the origin, like ViSP's mbt/cube.cao.
TriangleMesh BuildCubeMesh(double side_m);

}  // namespace homing::models
