#pragma once
// The rover scene the rover benchmarks share (private to bench/): the Mars yard with its
// large rock (the rover kinds' default terrain) and a navcam (1024x768, f = 6 mm, 4.65 um).
#include <expected>

#include "homing/core/error.hpp"
#include "homing/core/pinhole_camera.hpp"
#include "homing/sim/rover_world.hpp"

namespace homing::bench {

inline std::expected<sim::RoverWorld, core::Error> NavcamBenchWorld() {
  sim::RoverWorldParams wp;
  wp.terrain.size_m = 30.0;
  wp.rocks.push_back({});
  wp.rocks.back().rock.radii_m = core::Vec3(0.45, 0.65, 0.42);
  auto world = sim::RoverWorld::Create(wp);
  if (!world) return std::unexpected(core::Error::Internal(world.error()));
  return std::move(*world);
}

inline core::PinholeCamera NavcamBenchCamera() {
  core::PinholeCamera cam;
  cam.width_px = 1024, cam.height_px = 768, cam.fx = cam.fy = 0.006 / 4.65e-6, cam.cx = 511.5, cam.cy = 383.5;
  return cam;
}

}  // namespace homing::bench
