#include "homing/arm/serial_chain.hpp"

#include <fmt/format.h>

#include <cmath>

#include "homing/core/so3.hpp"

namespace homing::arm {
namespace {

core::SE3 Rz(double t) { return core::SE3(core::ExpSO3(core::Vec3(0, 0, t)), core::Vec3::Zero()); }
core::SE3 Rx(double t) { return core::SE3(core::ExpSO3(core::Vec3(t, 0, 0)), core::Vec3::Zero()); }
core::SE3 T(double x, double z) { return core::SE3(core::Mat3::Identity(), core::Vec3(x, 0, z)); }

// The transform from link i-1 to link i.
core::SE3 JointTransform(DhConvention c, const DhJoint& j, double q) {
  const double theta = j.prismatic ? j.theta_offset_rad : q + j.theta_offset_rad;
  const double d = j.prismatic ? j.d_m + q : j.d_m;
  if (c == DhConvention::kStandard) return Rz(theta) * T(0, d) * T(j.a_m, 0) * Rx(j.alpha_rad);
  return Rx(j.alpha_rad) * T(j.a_m, 0) * Rz(theta) * T(0, d);
}

}  // namespace

std::expected<void, std::string> SerialChain::Validate() const {
  if (joints.empty()) return std::unexpected(name + ": a chain needs at least one joint");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const DhJoint& j = joints[i];
    if (!(std::isfinite(j.theta_offset_rad) && std::isfinite(j.d_m) && std::isfinite(j.a_m) &&
          std::isfinite(j.alpha_rad))) {
      return std::unexpected(fmt::format("{}: joint {}: DH parameters must be finite", name, i + 1));
    }
    if (!(j.min_rad < j.max_rad)) return std::unexpected(fmt::format("{}: joint {}: min_rad >= max_rad", name, i + 1));
    if (!(j.max_velocity_rad_s > 0))
      return std::unexpected(fmt::format("{}: joint {}: max_velocity_rad_s must be positive", name, i + 1));
  }
  return {};
}

std::vector<int> SerialChain::JointsOutsideLimits(const JointVector& q, double tol) const {
  std::vector<int> out;
  for (int i = 0; i < dof() && i < q.size(); ++i)
    if (!(q[i] >= joints[i].min_rad - tol && q[i] <= joints[i].max_rad + tol)) out.push_back(i);
  return out;
}

std::vector<core::SE3> LinkFrames(const SerialChain& chain, const JointVector& q) {
  std::vector<core::SE3> frames;
  core::SE3 M;
  for (int i = 0; i < chain.dof(); ++i) {
    M = M * JointTransform(chain.convention, chain.joints[i], q[i]);
    frames.push_back(M);
  }
  return frames;
}

core::SE3 ForwardKinematics(const SerialChain& chain, const JointVector& q) { return LinkFrames(chain, q).back(); }

core::SE3 ToolPose(const SerialChain& chain, const JointVector& q) { return ForwardKinematics(chain, q) * chain.eMt; }

Jacobian BaseJacobian(const SerialChain& chain, const JointVector& q) {
  const int n = chain.dof();
  Jacobian J(6, n);
  const auto frames = LinkFrames(chain, q);
  const core::Vec3 p_e = frames.back().translation();
  // Joint i turns about the z axis of frame i-1 (standard DH) or of frame i (modified).
  for (int i = 0; i < n; ++i) {
    core::SE3 axis_frame;
    if (chain.convention == DhConvention::kStandard) {
      if (i > 0) axis_frame = frames[i - 1];
    } else {
      axis_frame = frames[i];
    }
    const core::Vec3 z = axis_frame.rotation().col(2), o = axis_frame.translation();
    if (chain.joints[i].prismatic) {  // translation along z, no rotation
      J.block<3, 1>(0, i) = z;
      J.block<3, 1>(3, i).setZero();
    } else {
      J.block<3, 1>(0, i) = z.cross(p_e - o);
      J.block<3, 1>(3, i) = z;
    }
  }
  return J;
}

Jacobian EndEffectorJacobian(const SerialChain& chain, const JointVector& q) {
  const core::Mat3 eRf = ForwardKinematics(chain, q).rotation().transpose();
  Jacobian J = BaseJacobian(chain, q);
  J.topRows<3>() = eRf * J.topRows<3>();
  J.bottomRows<3>() = eRf * J.bottomRows<3>();
  return J;
}

Jacobian ToolJacobian(const SerialChain& chain, const JointVector& q) {
  // tVe maps e's twist (in e) to t's twist (in t): the adjoint of tMe.
  return chain.eMt.Inverse().Adjoint() * EndEffectorJacobian(chain, q);
}

}  // namespace homing::arm
