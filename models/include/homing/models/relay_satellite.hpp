#pragma once
// homing's second satellite, of a layout unlike the mock-up's: a squat relay
// satellite at 1/50 scale with one solar wing of two panels on +x only, one large
// reflector on a boom off the -x face, a sensor mast protruding along -y with a box at its
// tip, and a docking ring centred on the +z approach face. Object frame: origin at the bus
// centre, +z out of the approach face. Lengths in mock-up metres.
#include "homing/models/line_model.hpp"
#include "homing/models/mesh.hpp"

namespace homing::models {

struct RelaySatelliteParams {
  core::Vec3 bus_size_m{0.060, 0.040, 0.036};
  int panels = 2;
  double panel_length_m = 0.055;  // along x
  double panel_width_m = 0.040;   // along y
  double panel_thickness_m = 0.0008;
  double panel_gap_m = 0.002;
  double yoke_length_m = 0.020;
  double wing_angle_rad = 0.0;  // about the wing's axis (x); pi/2 turns it edge-on to +z (the singular case)
  double reflector_diameter_m = 0.056;
  double reflector_depth_m = 0.009;
  double reflector_tilt_rad = 0.25;  // of its axis from +z toward -x
  double mast_length_m = 0.050;      // along -y from the -y face
  double mast_half_width_m = 0.0015;
  double tip_half_size_m = 0.005;  // the sensor box at the mast's end
  double ring_outer_radius_m = 0.010;
  double ring_inner_radius_m = 0.0082;
  double ring_height_m = 0.006;
  int segments = 48;
};

TriangleMesh BuildRelaySatelliteMesh(const RelaySatelliteParams& p);
// far: bus box, the wing's outline, the reflector's rim; near: bus box, docking ring,
// reflector rim, the mast's edges and its tip box; detailed: the near model with every
// panel's outline.
LineModel BuildRelayFarModel(const RelaySatelliteParams& p);
LineModel BuildRelayNearModel(const RelaySatelliteParams& p);
LineModel BuildRelayDetailedModel(const RelaySatelliteParams& p);

}  // namespace homing::models
