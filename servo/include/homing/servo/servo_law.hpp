#pragma once
// The visual-servo control laws of seed 004 section III: v = -lambda L^+ (s - s*) (eq. 3)
// with a constant or adaptive gain, for the 2 1/2 D feature set s = (x, y, theta-u_z, t)
// (eq. 2: x, y the image of the mock-up centre, theta-u_z of cdRc, t = cdtc), and for
// comparison IBVS (image points) and PBVS (cdtc and theta-u of cdRc). The interaction
// matrix is estimated from the tracked pose (the current one, ViSP's CURRENT type).
#include <vector>

#include "homing/core/se3.hpp"
#include "homing/servo/features.hpp"

namespace homing::servo {

// lambda(|e|_inf) = (l0 - linf) exp(-slope0 |e|_inf / (l0 - linf)) + linf (vpAdaptiveGain);
// constant when l0 == linf.
struct Gain {
  double lambda_0 = 0.5, lambda_inf = 0.5, slope_0 = 0.0;

  static Gain Constant(double lambda) { return {lambda, lambda, 0.0}; }
  static Gain Adaptive(double lambda_0, double lambda_inf, double slope_0) { return {lambda_0, lambda_inf, slope_0}; }
  double At(double error_inf_norm) const;
};

struct ServoOutput {
  core::Twist v = core::Twist::Zero();  // camera twist (v, w), camera frame
  Eigen::VectorXd error;                // s - s*
  Interaction L;
  double lambda = 0.0;
};

// v = -lambda L^+ e, the pseudo-inverse by SVD (as vpServo's PSEUDO_INVERSE).
ServoOutput ServoLaw(const Interaction& L, const Eigen::VectorXd& error, const Gain& gain);

// Seed 004 eqs. 2-3. `target_o`: the tracked point (mock-up centre) in the object frame;
// cMo the tracked pose, cdMo the desired one.
ServoOutput TwoHalfDServo(const core::SE3& cMo, const core::SE3& cdMo, const core::Vec3& target_o, const Gain& gain);
// PBVS: s = (cdtc, theta-u(cdRc)), both regulated to 0.
ServoOutput PositionBasedServo(const core::SE3& cMo, const core::SE3& cdMo, const Gain& gain);
// IBVS on object points (at least 3; the model's corners), depths from the current pose.
ServoOutput ImageBasedServo(const core::SE3& cMo, const core::SE3& cdMo, const std::vector<core::Vec3>& points_o,
                            const Gain& gain);

}  // namespace homing::servo
