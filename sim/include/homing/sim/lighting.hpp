#pragma once
// Lights of the rendered scene, in the world frame. Radiometry is in arbitrary but
// consistent units: a sun of irradiance 1 on a white Lambertian surface facing it gives
// radiance 1/pi; the sensor's exposure maps radiance to electrons.
#include <expected>
#include <string>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/core/types.hpp"

namespace homing::sim {

struct DirectionalLight {                        // the sun
  core::Vec3 direction_w = core::Vec3(0, 0, 1);  // unit vector toward the light
  double irradiance = 1.0;
  bool shadows = true;
};

struct SpotLight {  // the lab's spots (seed 004 section IV.A)
  core::Vec3 position_w = core::Vec3::Zero();
  core::Vec3 axis_w = core::Vec3(0, 0, 1);  // unit, the direction the spot points
  double intensity = 1.0;                   // irradiance at 1 m on the axis
  double inner_half_angle_rad = 0.3;        // full intensity inside
  double outer_half_angle_rad = 0.5;        // zero outside, smooth in between
  bool shadows = true;
};

struct Lighting {
  double ambient = 0.02;  // irradiance reaching every surface (Earth albedo, scattered light)
  std::vector<DirectionalLight> suns;
  std::vector<SpotLight> spots;

  std::expected<void, core::InputError> Validate() const;
};

// Abrupt illumination changes at given times (seed 004 Fig. 8 and 12): the lighting in
// force at time t is the last entry whose start_s <= t.
struct LightingSchedule {
  struct Entry {
    double start_s = 0.0;
    Lighting lighting;
  };
  std::vector<Entry> entries;  // sorted by start_s

  const Lighting& At(double t_s) const;
  // Index of the entry in force at t (how many changes have happened).
  int IndexAt(double t_s) const;
};

}  // namespace homing::sim
