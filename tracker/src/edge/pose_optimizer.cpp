#include "homing/tracker/edge/pose_optimizer.hpp"

#include <cmath>

namespace homing::tracker::edge {
namespace {

struct Linearization {
  std::vector<Eigen::VectorXd> residuals;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6>> jacobians;
};

Linearization LinearizeAll(const std::vector<EdgeModality*>& modalities, const core::PinholeCamera& camera,
                           const core::SE3& cMo) {
  Linearization l;
  for (const EdgeModality* m : modalities) {
    Eigen::VectorXd r;
    Eigen::Matrix<double, Eigen::Dynamic, 6> J;
    m->Linearize(camera, cMo, r, J);
    l.residuals.push_back(std::move(r));
    l.jacobians.push_back(std::move(J));
  }
  return l;
}

double WeightedCost(const Linearization& l, const std::vector<Eigen::VectorXd>& weights) {
  double cost = 0.0;
  for (std::size_t i = 0; i < l.residuals.size(); ++i) {
    if (weights[i].size() == l.residuals[i].size())
      cost += (weights[i].array() * l.residuals[i].array().square()).sum();
  }
  return cost;
}

}  // namespace

PoseSolution OptimizePose(const std::vector<EdgeModality*>& modalities, const core::PinholeCamera& camera,
                          const core::SE3& cMo, int max_iterations, double convergence_px,
                          const Eigen::Matrix<bool, 6, 1>& free_dof) {
  PoseSolution out;
  out.cMo = cMo;
  core::Mat6 H = core::Mat6::Zero();
  double weighted_ss = 0.0, weight_sum = 0.0;
  double lambda = 1e-3;  // Levenberg-Marquardt damping, relative to diag(H) (Marquardt's 1e-3)
  Linearization lin = LinearizeAll(modalities, camera, out.cMo);
  for (int it = 0; it < max_iterations; ++it) {
    H.setZero();
    core::Vec6 g = core::Vec6::Zero();
    weighted_ss = weight_sum = 0.0;
    int used = 0;
    std::vector<Eigen::VectorXd> weights(modalities.size());
    for (std::size_t i = 0; i < modalities.size(); ++i) {
      const Eigen::VectorXd& r = lin.residuals[i];
      const auto& J = lin.jacobians[i];
      if (r.size() == 0) continue;
      // Robust weights per modality: each has its own residual scale (seed 004 eq. 1's rho).
      weights[i] = core::ComputeRobustWeights(r, modalities[i]->params().estimator).weights;
      const Eigen::VectorXd& w = weights[i];
      H += J.transpose() * w.asDiagonal() * J;
      g += J.transpose() * (w.array() * r.array()).matrix();
      weighted_ss += (w.array() * r.array().square()).sum();
      weight_sum += w.sum();
      used += static_cast<int>(r.size());
    }
    out.used_sites = used;
    out.iterations = it + 1;
    if (used < 6) return out;
    for (int i = 0; i < 6; ++i) {
      if (free_dof[i]) continue;
      H.row(i).setZero();
      H.col(i).setZero();
      H(i, i) = 1.0;
      g[i] = 0.0;
    }
    // Levenberg-Marquardt: a step is taken only if it lowers the weighted cost (with this
    // iteration's weights); a direction the sites do not constrain (e.g. when the robust
    // weights leave only two parallel edges) gets damped instead of a wild Gauss-Newton step.
    const core::Vec6 diag = H.diagonal().cwiseMax(1e-12);
    bool accepted = false;
    core::Vec6 delta = core::Vec6::Zero();
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      core::Mat6 A = H;
      A.diagonal() += lambda * diag;
      delta = -A.ldlt().solve(g);
      if (!delta.allFinite()) break;
      const core::SE3 candidate = core::SE3::Exp(delta) * out.cMo;
      Linearization next = LinearizeAll(modalities, camera, candidate);
      if (WeightedCost(next, weights) <= weighted_ss) {
        accepted = true;
        out.cMo = candidate;
        lin = std::move(next);
        lambda = std::max(lambda / 10.0, 1e-7);
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) {  // no step lowers the cost: at the minimum
      out.converged = true;
      break;
    }
    // Converged when the step moves the sites by less than convergence_px (rms).
    double moved = 0.0;
    int count = 0;
    for (const auto& J : lin.jacobians) {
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
