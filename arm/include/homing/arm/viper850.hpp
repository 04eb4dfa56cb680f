#pragma once
// The 6-DOF arm carrying the chaser camera: the Adept Viper 850 geometry ViSP ships
// (vpViper850: a1 0.075, d1 0.335, a2 0.365, a3 0.090, d4 0.405, d6 0.080 + 0.1016 m (the
// tool changer); its software
// joint limits) as a standard-DH chain, with the hand-eye transform eMc to the camera.
// Joint velocity limits are the manufacturer's (deg/s: 250, 250, 250, 375, 375, 600),
// scaled down for a laboratory rendezvous by `velocity_scale`.
#include "homing/arm/serial_chain.hpp"

namespace homing::arm {

SerialChain Viper850(const core::SE3& eMc = core::SE3(), double velocity_scale = 1.0);

// The Viper 850 on a linear rail (a prismatic first joint of `rail_length_m`, 0.25 m/s):
// seed 004's camera travels 1.56 m to 0.135 m from the mock-up, more than the arm's reach.
// Rail frame: z along the rail; the arm's base frame follows with z up (alpha -90 deg).
SerialChain Viper850OnRail(double rail_length_m, const core::SE3& eMc = core::SE3(), double velocity_scale = 1.0);

// The rover's pan/tilt mast (seed 001): pan about the mast's vertical axis, tilt about
// the horizontal axis `mast_height_m` above the deck, the camera `camera_offset_m` ahead
// of the tilt axis. Base frame: z up; at zero the camera looks along the base's +x.
SerialChain PanTiltMast(double mast_height_m = 1.5, double camera_offset_m = 0.1);

}  // namespace homing::arm
