#include "homing/tracker/edge/pose_optimizer.hpp"

#include <cmath>

namespace homing::tracker::edge {

PoseSolution OptimizePose(const std::vector<EdgeModality*>& modalities, const core::PinholeCamera& camera,
                          const core::SE3& cMo, int max_iterations, double convergence_px) {
  PoseSolution out;
  out.cMo = cMo;
  core::Mat6 H = core::Mat6::Zero();
  double weighted_ss = 0.0, weight_sum = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    H.setZero();
    core::Vec6 g = core::Vec6::Zero();
    weighted_ss = weight_sum = 0.0;
    int used = 0;
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6>> jacobians;
    for (const EdgeModality* m : modalities) {
      Eigen::VectorXd r;
      Eigen::Matrix<double, Eigen::Dynamic, 6> J;
      m->Linearize(camera, out.cMo, r, J);
      if (r.size() == 0) continue;
      // Robust weights per modality: each has its own residual scale (seed 004 eq. 1's rho).
      const core::RobustWeights w = core::ComputeRobustWeights(r, m->params().estimator);
      H += J.transpose() * w.weights.asDiagonal() * J;
      g += J.transpose() * (w.weights.array() * r.array()).matrix();
      weighted_ss += (w.weights.array() * r.array().square()).sum();
      weight_sum += w.weights.sum();
      used += static_cast<int>(r.size());
      jacobians.push_back(std::move(J));
    }
    out.used_sites = used;
    out.iterations = it + 1;
    if (used < 6) return out;
    Eigen::LDLT<core::Mat6> ldlt(H + 1e-9 * core::Mat6::Identity());
    const core::Vec6 delta = -ldlt.solve(g);
    if (!delta.allFinite()) return out;
    out.cMo = core::SE3::Exp(delta) * out.cMo;
    // Converged when the step moves the sites by less than convergence_px (rms).
    double moved = 0.0;
    int count = 0;
    for (const auto& J : jacobians) {
      moved += (J * delta).squaredNorm();
      count += static_cast<int>(J.rows());
    }
    if (std::sqrt(moved / std::max(1, count)) < convergence_px) {
      out.converged = true;
      break;
    }
  }
  const double dof = std::max(1.0, weight_sum - 6.0);
  const double sigma2 = weighted_ss / dof;
  out.residual_rms_px = weight_sum > 0 ? std::sqrt(weighted_ss / weight_sum) : 0.0;
  if (out.used_sites >= 6) out.covariance = sigma2 * H.ldlt().solve(core::Mat6::Identity());
  return out;
}

}  // namespace homing::tracker::edge
