#pragma once
// Seed 004 Fig. 5: the mock-up is 1/50 of the satellite and the lab camera is not the
// 5 deg flight camera, so distances map by the ratio that gives the target the same size
// in the image: dz_exp / dz_real ~= 0.0024 over 56 m to 800 m (1.56 m <-> 642 m,
// 0.135 m <-> 56 m). Lateral motions in the image match when lateral displacements scale
// by the model scale (1/50) times the same ratio of focal lengths.
#include "homing/core/pinhole_camera.hpp"

namespace homing::models {

struct SpaceScaling {
  double model_scale = 1.0 / 50.0;  // mock-up size / satellite size
  double distance_ratio = 0.0024;   // dz_exp / dz_real (seed 004 Fig. 5)
  double flight_fov_deg = 5.0;      // chaser camera field of view, x and y

  double ToSpaceDistance(double mockup_m) const { return mockup_m / distance_ratio; }
  double ToMockupDistance(double space_m) const { return space_m * distance_ratio; }
  // The lab camera's focal length (pixels) that keeps image sizes equal, for an image
  // `width_px` wide: f_lab = f_flight * distance_ratio / model_scale.
  double LabFocalPx(int width_px) const;
  // That lab camera: an ideal pinhole with the principal point at the image centre.
  core::PinholeCamera LabCamera(int width_px = 640, int height_px = 480) const;
  // Axial speed in space that gives the same motion per frame: the lab runs at
  // lab_rate_hz, the flight camera at space_rate_hz (seed 004: 0.015 m/s at 15 Hz in the
  // lab is 0.40 m/s at 1 Hz in space).
  double ToSpaceSpeed(double mockup_m_per_s, double lab_rate_hz = 15.0, double space_rate_hz = 1.0) const {
    return mockup_m_per_s / lab_rate_hz / distance_ratio * space_rate_hz;
  }
};

}  // namespace homing::models
