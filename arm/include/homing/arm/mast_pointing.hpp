#pragma once
// Pointing the pan/tilt mast so the left camera looks at a 3-D target (seed 000 "Point
// Mast", seed 001 section 4.1 step 2). The simple solution assumes the camera sits on
// the pan and tilt axes, aligned with the head; the precise one accounts for the
// camera's offset and misalignment (its calibrated pose on the head) and solves for
// the angles that put the target on the camera's optical axis.
#include <expected>
#include <string>

#include "homing/arm/serial_chain.hpp"

namespace homing::arm {

struct MastAngles {
  double pan_rad = 0.0;   // about the mast's vertical axis, positive to the left
  double tilt_rad = 0.0;  // positive looking down
  JointVector q() const {
    JointVector v(2);
    v << pan_rad, tilt_rad;
    return v;
  }
};

// The mast chain (PanTiltMast) in the rover frame r: its base is the rover frame.
// tMc: the left camera in the chain's tool frame (offset and misalignment).
struct MastRig {
  SerialChain chain;
  core::SE3 tMc;
  core::SE3 rMc(const MastAngles& a) const { return ToolPose(chain, a.q()) * tMc; }
};

// Aligned cameras at the mast head: pan = atan2(y, x), tilt = atan2(h - z, horizontal).
MastAngles PointMastSimple(const core::Vec3& target_r, double mast_height_m);

// Angles that put target_r on the left camera's optical axis (camera x = y = 0), by
// Gauss-Newton from the simple solution; fails outside the joint limits or when it
// does not converge (a target too close to the pan axis).
std::expected<MastAngles, std::string> PointMastPrecise(const MastRig& rig, const core::Vec3& target_r,
                                                        double mast_height_m);

}  // namespace homing::arm
