#include "homing/arm/velocity_control.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "homing/core/svd.hpp"

namespace homing::arm {

JointCommand ToolTwistToJointVelocities(const SerialChain& chain, const JointVector& q, const core::Twist& v,
                                        const VelocityControlParams& p) {
  JointCommand out;
  const Jacobian J = ToolJacobian(chain, q);
  const int n = chain.dof();
  const core::SvdX svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  out.min_singular_value = s.size() > 0 ? s[s.size() - 1] : 0.0;
  // Damped least squares: lambda^2 = max^2 (1 - (s_min / threshold)^2) below the threshold.
  if (out.min_singular_value < p.singular_threshold) {
    const double r = out.min_singular_value / p.singular_threshold;
    out.damping = p.max_damping * std::sqrt(std::max(0.0, 1.0 - r * r));
  }
  const double l2 = out.damping * out.damping;
  Eigen::VectorXd inv_s(s.size());
  for (int i = 0; i < s.size(); ++i) inv_s[i] = s[i] / (s[i] * s[i] + l2);
  const Eigen::MatrixXd J_pinv = svd.matrixV() * inv_s.asDiagonal() * svd.matrixU().transpose();
  out.qdot = J_pinv * v;
  // Joint-limit avoidance in the null space (redundant directions only; a 6-DOF arm at a
  // 6-DOF task has none away from singularities, so the cut below is what protects it).
  Eigen::VectorXd repulse = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    const DhJoint& j = chain.joints[i];
    const double margin = p.limit_margin_fraction * (j.max_rad - j.min_rad);
    if (q[i] > j.max_rad - margin) repulse[i] = -p.avoidance_gain * (q[i] - (j.max_rad - margin)) / margin;
    if (q[i] < j.min_rad + margin) repulse[i] = p.avoidance_gain * ((j.min_rad + margin) - q[i]) / margin;
  }
  out.qdot += (Eigen::MatrixXd::Identity(n, n) - J_pinv * J) * repulse;
  // Inside the margin, motion toward the limit slows linearly to zero at the limit.
  for (int i = 0; i < n; ++i) {
    const DhJoint& j = chain.joints[i];
    const double margin = p.limit_margin_fraction * (j.max_rad - j.min_rad);
    if (out.qdot[i] > 0 && q[i] > j.max_rad - margin) out.qdot[i] *= std::clamp((j.max_rad - q[i]) / margin, 0.0, 1.0);
    if (out.qdot[i] < 0 && q[i] < j.min_rad + margin) out.qdot[i] *= std::clamp((q[i] - j.min_rad) / margin, 0.0, 1.0);
  }
  // Uniform saturation keeps the direction of the commanded motion.
  double scale = 1.0;
  for (int i = 0; i < n; ++i) {
    const double a = std::abs(out.qdot[i]);
    if (a > chain.joints[i].max_velocity_rad_s) scale = std::min(scale, chain.joints[i].max_velocity_rad_s / a);
  }
  out.qdot *= scale;
  out.saturation_scale = scale;
  return out;
}

JointVector IntegrateJoints(const SerialChain& chain, const JointVector& q, const JointVector& qdot, double dt,
                            std::vector<int>* clamped) {
  JointVector next = q + qdot * dt;
  for (int i = 0; i < chain.dof(); ++i) {
    const DhJoint& j = chain.joints[i];
    if (next[i] > j.max_rad || next[i] < j.min_rad) {
      next[i] = std::clamp(next[i], j.min_rad, j.max_rad);
      if (clamped != nullptr) clamped->push_back(i);
    }
  }
  return next;
}

std::expected<JointVector, std::string> InverseKinematics(const SerialChain& chain, const core::SE3& goal,
                                                          const JointVector& seed, const InverseKinematicsParams& p) {
  if (seed.size() != chain.dof())
    return std::unexpected(fmt::format("seed has {} joints, the chain {}", seed.size(), chain.dof()));
  JointVector q = seed;
  for (int it = 0; it < p.max_iterations; ++it) {
    const core::SE3 fMt = ToolPose(chain, q);
    // The tool-frame twist that takes the current tool pose to the goal.
    const core::Twist e = (fMt.Inverse() * goal).Log();
    if (e.head<3>().norm() < p.tolerance_m && e.tail<3>().norm() < p.tolerance_rad) {
      if (!chain.JointsOutsideLimits(q).empty())
        return std::unexpected(std::string("the solution violates joint limits"));
      return q;
    }
    const Jacobian J = ToolJacobian(chain, q);
    const double lambda = 1e-6;
    const Eigen::MatrixXd A = J * J.transpose() + lambda * Eigen::MatrixXd::Identity(6, 6);
    q += J.transpose() * A.ldlt().solve(e);
    for (int i = 0; i < chain.dof(); ++i) q[i] = std::clamp(q[i], chain.joints[i].min_rad, chain.joints[i].max_rad);
  }
  return std::unexpected(fmt::format("no solution within {} iterations (unreachable pose?)", p.max_iterations));
}

std::expected<JointVector, std::string> InverseKinematics(const SerialChain& chain, const core::SE3& goal,
                                                          const std::vector<JointVector>& seeds,
                                                          const InverseKinematicsParams& p) {
  std::expected<JointVector, std::string> best = std::unexpected(std::string("no seed given"));
  for (const JointVector& seed : seeds) {
    auto q = InverseKinematics(chain, goal, seed, p);
    if (q && (!best || JointLimitMargin(chain, *q) > JointLimitMargin(chain, *best))) best = std::move(q);
    if (!q && !best) best = std::move(q);  // keep the last reason while nothing succeeded
  }
  return best;
}

double JointLimitMargin(const SerialChain& chain, const JointVector& q) {
  double margin = 0.5;
  for (int i = 0; i < chain.dof(); ++i) {
    const DhJoint& j = chain.joints[i];
    margin = std::min(margin, std::min(q[i] - j.min_rad, j.max_rad - q[i]) / (j.max_rad - j.min_rad));
  }
  return margin;
}

}  // namespace homing::arm
