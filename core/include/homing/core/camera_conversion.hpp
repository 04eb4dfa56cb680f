#pragma once
// Exact conversions between the pinhole and the CAHV family. A pinhole camera in the
// camera frame plus its pose in a reference frame W (wMc) is a CAHV model in W; radial
// distortion k1, k2 about the principal axis is a CAHVOR model with O = A.
#include <expected>
#include <string>

#include "homing/core/cahv_camera.hpp"
#include "homing/core/pinhole_camera.hpp"
#include "homing/core/se3.hpp"

namespace homing::core {

// C = camera centre, A = z axis, H = fx x + cx A, V = fy y + cy A (all in W).
// Fails if the pinhole model has distortion.
std::expected<CahvCamera, std::string> PinholeToCahv(const PinholeCamera& camera, const SE3& wMc);
// Radial-only pinhole (k1, k2; no tangential, k3..k6) to CAHVOR with O = A, r0 = 0,
// r1 = k1, r2 = k2. Fails for any other distortion term.
std::expected<CahvorCamera, std::string> PinholeToCahvor(const PinholeCamera& camera, const SE3& wMc);

struct PinholeFromCahv {
  PinholeCamera camera;
  SE3 wMc;                // camera frame (x = H', y = V', z = A) in W
  double skew_rad = 0.0;  // angle between H' and V' minus 90 deg
};
// Inverse of PinholeToCahv. A CAHV model whose H' and V' are not orthogonal (a skewed
// sensor) cannot be represented without skew: fails if |skew| > max_skew_rad.
std::expected<PinholeFromCahv, std::string> CahvToPinhole(const CahvCamera& cahv, double max_skew_rad = 1e-6);
// Inverse of PinholeToCahvor; needs O parallel to A (within max_skew_rad). r0 is folded
// into the focal length.
std::expected<PinholeFromCahv, std::string> CahvorToPinhole(const CahvorCamera& cahvor, double max_skew_rad = 1e-6);

}  // namespace homing::core
