#pragma once
// Satellites of other layouts, drawn from a seed: a bus (box, hexagonal or octagonal prism,
// cylinder) with a docking ring on +z (the docking axis) and often a launcher adapter on -z;
// zero to four solar wings of one to six panels on yokes, each turned about its own axis by
// any angle (edge-on to the docking axis included); dishes and reflectors on booms, whip
// antennas, thrusters. Materials: MLI, dark solar cells, white radiators, bare metal, black
// paint. The largest extent (the span) is 0.35-0.8 m, the mock-up's 1/50 scale (its span is
// 0.58 m). The result is a mesh with materials and nothing else: a tracker derives its line
// models from it.
//
// Seeds below kFirstTestSeed are the tuning split (tuning and tests); seeds from it on are the
// test split, which no parameter, threshold or test is fitted on (docs/results/rendezvous.md).
#include <cstdint>
#include <string>

#include "homing/models/mesh.hpp"

namespace homing::models {

inline constexpr std::uint64_t kFirstTestSeed = 1000;

enum class BusShape { kBox, kHexagonalPrism, kOctagonalPrism, kCylinder };
std::string ToString(BusShape shape);

// What a seed drew (for listings and tests); the mesh follows from it.
struct SatelliteDesign {
  std::uint64_t seed = 0;
  BusShape bus = BusShape::kBox;
  double bus_half_x_m = 0, bus_half_y_m = 0, bus_half_z_m = 0;  // a prism's or cylinder's radius in x and y
  int wings = 0;
  int panels_per_wing = 0;
  double wing_angle_deg = 0.0;  // the first wing's turn about its axis (0: cells face +z)
  int dishes = 0, antennas = 0, thrusters = 0;
  bool adapter = false;
  double span_m = 0.0;             // the mesh's largest extent
  double approach_face_z_m = 0.0;  // the mesh's largest z (the docking ring's face)
};

struct GeneratedSatellite {
  SatelliteDesign design;
  TriangleMesh mesh;  // object frame: the bus centred at the origin, the docking axis +z
};

GeneratedSatellite GenerateSatellite(std::uint64_t seed);

}  // namespace homing::models
