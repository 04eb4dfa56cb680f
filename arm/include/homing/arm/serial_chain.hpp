#pragma once
// Serial-chain kinematics from Denavit-Hartenberg parameters, standard (Rz(theta) Tz(d)
// Tx(a) Rx(alpha)) or modified (Craig: Rx(alpha) Tx(a) Rz(theta) Tz(d)), revolute joints:
// forward kinematics, the base and end-effector Jacobians, a tool (camera) frame on the
// flange, joint position and velocity limits; revolute or prismatic joints. Frames: f the chain's base, e the last
// link's frame (the flange), t the tool, e.g. the camera (fMt = fMe * eMt).
#include <expected>
#include <string>
#include <vector>

#include "homing/core/se3.hpp"
#include "homing/core/types.hpp"

namespace homing::arm {

using JointVector = Eigen::VectorXd;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // rows: (v, w)

enum class DhConvention { kStandard, kModified };

struct DhJoint {
  double theta_offset_rad = 0.0;  // added to the joint variable (revolute)
  double d_m = 0.0;
  double a_m = 0.0;
  double alpha_rad = 0.0;
  double min_rad = -3.14159265358979, max_rad = 3.14159265358979;
  double max_velocity_rad_s = 1.0;
  bool prismatic = false;  // the joint variable adds to d (metres; limits and velocity in m, m/s)
};

struct SerialChain {
  std::string name;
  DhConvention convention = DhConvention::kStandard;
  std::vector<DhJoint> joints;
  core::SE3 eMt;  // the tool (camera) frame on the flange

  int dof() const { return static_cast<int>(joints.size()); }
  std::expected<void, std::string> Validate() const;
  // Joints outside [min, max] (indices), for limit reports.
  std::vector<int> JointsOutsideLimits(const JointVector& q, double tolerance_rad = 1e-9) const;
};

// fMe, and every link's frame f M_i (i = 1..n; the last is fMe).
core::SE3 ForwardKinematics(const SerialChain& chain, const JointVector& q);
std::vector<core::SE3> LinkFrames(const SerialChain& chain, const JointVector& q);
// fMt = fMe * eMt.
core::SE3 ToolPose(const SerialChain& chain, const JointVector& q);

// fJe: the twist of frame e (linear velocity of its origin, angular velocity), in the
// base frame, per joint velocity.
Jacobian BaseJacobian(const SerialChain& chain, const JointVector& q);
// eJe: the same twist expressed in frame e (ViSP's get_eJe).
Jacobian EndEffectorJacobian(const SerialChain& chain, const JointVector& q);
// tJt: the tool's (camera's) twist in its own frame, what a visual servo commands.
Jacobian ToolJacobian(const SerialChain& chain, const JointVector& q);

}  // namespace homing::arm
