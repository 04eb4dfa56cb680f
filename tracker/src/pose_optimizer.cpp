#include "homing/tracker/pose_optimizer.hpp"

#include <cmath>
#include <vector>

#include "homing/core/irls.hpp"

namespace homing::tracker {
namespace {

// The stacked modalities as a core::LeastSquaresProblem on SE(3).
struct PoseProblem {
  using State = core::SE3;
  std::span<const ResidualBlock* const> modalities;
  Eigen::Matrix<bool, 6, 1> free_dof;
  // Each modality's row count in the last Evaluate: the weights follow the rows the
  // modalities really returned, not what CorrespondenceCount() promised.
  mutable std::vector<Eigen::Index> block_rows;

  void Evaluate(const State& cMo, Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
    std::vector<Eigen::VectorXd> rs(modalities.size());
    std::vector<PoseJacobian> Js(modalities.size());
    Eigen::Index rows = 0;
    block_rows.assign(modalities.size(), 0);
    for (std::size_t i = 0; i < modalities.size(); ++i) {
      modalities[i]->Linearize(cMo, rs[i], Js[i]);
      block_rows[i] = rs[i].size();
      rows += rs[i].size();
    }
    r.resize(rows);
    J.resize(rows, 6);
    Eigen::Index at = 0;
    for (std::size_t i = 0; i < modalities.size(); ++i) {
      r.segment(at, rs[i].size()) = rs[i];
      J.middleRows(at, rs[i].size()) = Js[i];
      at += rs[i].size();
    }
    for (int k = 0; k < 6; ++k) {
      if (!free_dof[k]) J.col(k).setZero();
    }
  }
  State Retract(const State& cMo, const Eigen::VectorXd& delta) const { return core::SE3::Exp(delta) * cMo; }

  // Each modality's block with its own estimator and scale (seed 004 eq. 1's rho).
  core::RobustWeights ComputeWeights(const Eigen::VectorXd& r) const {
    core::RobustWeights out{Eigen::VectorXd::Zero(r.size()), 0.0};
    Eigen::Index at = 0;
    for (std::size_t i = 0; i < modalities.size() && i < block_rows.size(); ++i) {
      const Eigen::Index n = std::min<Eigen::Index>(block_rows[i], r.size() - at);
      if (n <= 0) continue;
      const double sigma = modalities[i]->StandardDeviation();
      out.weights.segment(at, n) =
          core::ComputeRobustWeights(r.segment(at, n), modalities[i]->Estimator()).weights / (sigma * sigma);
      at += n;
    }
    return out;
  }
};

}  // namespace

PoseSolution OptimizePose(std::span<const ResidualBlock* const> modalities, const core::SE3& cMo,
                          const PoseOptimizerOptions& options) {
  PoseSolution out;
  out.pose = cMo;
  for (const ResidualBlock* m : modalities) out.used_residuals += m->CorrespondenceCount();
  if (out.used_residuals < 6) return out;
  core::IrlsOptions irls;
  irls.max_iterations = options.max_iterations;
  irls.residual_step_tolerance = options.convergence_px;
  irls.step_tolerance = 1e-14;
  irls.cost_tolerance = 0.0;
  irls.max_damping_attempts = 8;
  irls.min_damping = 1e-7;
  const PoseProblem problem{modalities, options.free_dof, {}};
  const auto sol = core::SolveIrls(problem, cMo, irls);
  out.pose = sol.x;
  out.iterations = sol.iterations;
  out.converged = sol.converged;
  out.failed = sol.failed;
  core::Mat6 H = sol.normal_matrix;
  for (int k = 0; k < 6; ++k) {
    if (options.free_dof[k]) continue;
    H.row(k).setZero(), H.col(k).setZero(), H(k, k) = 1.0;
  }
  // Covariance s^2 H^-1, s^2 the reduced chi-square: the weighted residual sum over the
  // effective residual count (the robust weights' sum, each block's 1 / sigma^2 taken out)
  // less 6. With every sigma 1 the count is the weights' sum.
  const double weighted_ss = (sol.weights.array() * sol.residuals.array().square()).sum();
  const double weight_sum = sol.weights.sum();
  double robust_count = 0.0;
  Eigen::Index at = 0;
  for (std::size_t i = 0; i < modalities.size() && i < problem.block_rows.size(); ++i) {
    const Eigen::Index n = std::min<Eigen::Index>(problem.block_rows[i], sol.weights.size() - at);
    if (n <= 0) continue;
    const double sigma = modalities[i]->StandardDeviation();
    robust_count += sigma * sigma * sol.weights.segment(at, n).sum();
    at += n;
  }
  out.residual_rms = weight_sum > 0 ? std::sqrt(weighted_ss / weight_sum) : 0.0;
  out.covariance = weighted_ss / std::max(1.0, robust_count - 6.0) * H.ldlt().solve(core::Mat6::Identity());
  return out;
}

}  // namespace homing::tracker
