#pragma once
// Iteratively reweighted least squares: robust Gauss-Newton or Levenberg-Marquardt on
// any problem that gives residuals and a Jacobian at a state and can retract a step
// onto its manifold (a vector space, SE(3), ...). The weights come from
// robust_weights.hpp and are recomputed at every iteration; a problem whose residuals
// come in blocks with their own estimators and scales (the tracker's modalities) weights
// them itself by providing ComputeWeights(r). This is homing's one solver: the rover's
// and the chaser's trackers, stereo and visual odometry all minimise through it.
#include <fmt/format.h>
#include <cmath>
#include <concepts>
#include <expected>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "homing/core/robust_weights.hpp"

namespace homing::core {

template <typename P>
concept LeastSquaresProblem = requires(const P& p, const typename P::State& x, const Eigen::VectorXd& delta,
                                       Eigen::VectorXd& r, Eigen::MatrixXd& J) {
  typename P::State;
  { p.Evaluate(x, r, J) } -> std::same_as<void>;  // r (m), J (m x n) at x
  { p.Retract(x, delta) } -> std::convertible_to<typename P::State>;
};

// A problem that weights its own residuals (each block with its own M-estimator).
template <typename P>
concept SelfWeightedProblem = requires(const P& p, const Eigen::VectorXd& r) {
  { p.ComputeWeights(r) } -> std::same_as<RobustWeights>;
};

struct IrlsOptions {
  int max_iterations = 30;
  bool levenberg_marquardt = true;  // false: plain Gauss-Newton steps
  double initial_damping = 1e-3;    // LM lambda, relative to diag(J^T W J)
  double step_tolerance = 1e-10;    // converged when |delta| falls below this
  double cost_tolerance = 1e-14;    // ... or the relative cost decrease does
  // ... or the step changes the residuals by less than this, rms of J delta (0: off);
  // the tracker's "sites move by less than 1e-3 px".
  double residual_step_tolerance = 0.0;
  int max_damping_attempts = 12;  // LM: damping increases tried per iteration
  double min_damping = 1e-12;     // LM: floor of lambda after a successful step
  bool robust = true;             // false: all weights 1 (ordinary least squares)
  MEstimatorParams estimator;

  std::expected<void, core::InputError> Validate() const {
    if (max_iterations < 1)
      return std::unexpected(core::FieldError("max_iterations", fmt::format("must be >= 1 (got {})", max_iterations)));
    if (!(initial_damping >= 0))
      return std::unexpected(
          core::FieldError("initial_damping", fmt::format("must be >= 0 (got {})", initial_damping)));
    if (!(step_tolerance > 0))
      return std::unexpected(core::FieldError("step_tolerance", fmt::format("must be > 0 (got {})", step_tolerance)));
    if (!(residual_step_tolerance >= 0))
      return std::unexpected(
          core::FieldError("residual_step_tolerance", fmt::format("must be >= 0 (got {})", residual_step_tolerance)));
    if (max_damping_attempts < 1)
      return std::unexpected(
          core::FieldError("max_damping_attempts", fmt::format("must be >= 1 (got {})", max_damping_attempts)));
    if (!(min_damping >= 0))
      return std::unexpected(core::FieldError("min_damping", fmt::format("must be >= 0 (got {})", min_damping)));
    return estimator.Validate();
  }
};

template <typename State>
struct IrlsResult {
  State x;
  int iterations = 0;
  bool converged = false;
  // A failure, never converged: a step or the normal equations were not finite, or fewer
  // usable (finite, weighted) residuals remain than there are unknowns.
  bool failed = false;
  double cost = 0.0;              // 1/2 sum w r^2 at the last linearisation
  Eigen::VectorXd residuals;      // at the last linearisation (sanitised: 0 where not finite)
  Eigen::VectorXd weights;        // the last robust weights
  double scale = 0.0;             // the last MAD scale
  Eigen::MatrixXd normal_matrix;  // J^T W J at x: the information matrix
  // Covariance of x: scale^2 (J^T W J)^-1 (the robust scale as the noise sigma).
  Eigen::MatrixXd Covariance() const {
    return scale * scale *
           normal_matrix.ldlt().solve(Eigen::MatrixXd::Identity(normal_matrix.rows(), normal_matrix.cols()));
  }
};

namespace irls_detail {
// Rows with a non-finite residual or Jacobian get weight 0 and are zeroed, so one bad
// measurement never turns the whole solve into NaN.
inline void SanitiseRows(Eigen::VectorXd& r, Eigen::MatrixXd& J, Eigen::VectorXd& w) {
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (!std::isfinite(r[i]) || !J.row(i).allFinite()) {
      r[i] = 0.0;
      J.row(i).setZero();
      w[i] = 0.0;
    }
  }
}
inline double WeightedCost(const Eigen::VectorXd& r, const Eigen::VectorXd& w) {
  double c = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (w[i] > 0.0 && std::isfinite(r[i])) c += w[i] * r[i] * r[i];
  }
  return 0.5 * c;
}
// The cost of a trial state: a weighted residual that stopped being finite there (a
// point pushed behind the camera) makes the trial worse than any finite cost, so a step
// never wins by losing its measurements.
inline double TrialCost(const Eigen::VectorXd& r, const Eigen::VectorXd& w) {
  if (r.size() != w.size()) return std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (w[i] > 0.0 && !std::isfinite(r[i])) return std::numeric_limits<double>::infinity();
  }
  return WeightedCost(r, w);
}

template <LeastSquaresProblem P>
RobustWeights WeightsOf(const P& problem, const Eigen::VectorXd& r, Eigen::Index n, const IrlsOptions& options) {
  if (!options.robust) {
    return {Eigen::VectorXd::Ones(r.size()), std::sqrt(r.squaredNorm() / std::max<Eigen::Index>(1, r.size() - n))};
  }
  if constexpr (SelfWeightedProblem<P>) {
    return problem.ComputeWeights(r);
  } else {
    return ComputeRobustWeights(r, options.estimator);
  }
}

struct Step {
  Eigen::VectorXd delta;
  double cost_after = 0.0;  // with the weights it was taken with
};

// One Levenberg-Marquardt iteration from the linearisation (H, g): tries increasing
// damping until a step lowers the cost with this iteration's weights. Returns the step
// taken, or nothing if none lowers it.
template <LeastSquaresProblem P>
std::optional<Step> DampedStep(const P& problem, IrlsResult<typename P::State>& out, const Eigen::MatrixXd& H,
                               const Eigen::VectorXd& g, double& lambda, const IrlsOptions& options) {
  Eigen::VectorXd r_try;
  Eigen::MatrixXd J_try;
  for (int attempt = 0; attempt < options.max_damping_attempts; ++attempt) {
    Eigen::MatrixXd A = H;
    A.diagonal() += lambda * H.diagonal() + Eigen::VectorXd::Constant(H.rows(), 1e-12);
    Eigen::VectorXd delta = -A.ldlt().solve(g);
    if (!delta.allFinite()) {
      out.failed = true;
      return std::nullopt;
    }
    auto x_try = problem.Retract(out.x, delta);
    problem.Evaluate(x_try, r_try, J_try);
    const double cost_try = TrialCost(r_try, out.weights);
    if (cost_try <= out.cost) {
      out.x = std::move(x_try);
      lambda = std::max(lambda / 10.0, options.min_damping);
      return Step{std::move(delta), cost_try};
    }
    lambda = std::max(lambda * 10.0, 1e-9);
  }
  return std::nullopt;
}
}  // namespace irls_detail

template <LeastSquaresProblem P>
IrlsResult<typename P::State> SolveIrls(const P& problem, typename P::State x0, const IrlsOptions& options = {}) {
  IrlsResult<typename P::State> out;
  out.x = std::move(x0);
  Eigen::MatrixXd J;
  double lambda = options.initial_damping;
  for (int it = 0; it < options.max_iterations; ++it) {
    problem.Evaluate(out.x, out.residuals, J);
    RobustWeights rw = irls_detail::WeightsOf(problem, out.residuals, J.cols(), options);
    out.weights = std::move(rw.weights);
    out.scale = rw.scale;
    irls_detail::SanitiseRows(out.residuals, J, out.weights);
    const Eigen::MatrixXd H = J.transpose() * out.weights.asDiagonal() * J;
    const Eigen::VectorXd g = J.transpose() * (out.weights.array() * out.residuals.array()).matrix();
    out.cost = irls_detail::WeightedCost(out.residuals, out.weights);
    out.normal_matrix = H;
    out.iterations = it + 1;
    if (!H.allFinite() || !g.allFinite() || (out.weights.array() > 0.0).count() < J.cols()) {
      out.failed = true;
      return out;
    }
    Eigen::VectorXd delta;
    if (!options.levenberg_marquardt) {
      delta = -H.ldlt().solve(g);
      if (!delta.allFinite()) {
        out.failed = true;
        return out;
      }
      out.x = problem.Retract(out.x, delta);
    } else {
      auto step = irls_detail::DampedStep(problem, out, H, g, lambda, options);
      // No step lowers the cost: at a minimum to numerical precision (unless it failed).
      if (!step) {
        out.converged = !out.failed;
        return out;
      }
      delta = std::move(step->delta);
      if (out.cost - step->cost_after <= options.cost_tolerance * std::max(out.cost, 1e-300)) {
        out.converged = true;
        return out;
      }
    }
    const bool small_step = delta.norm() < options.step_tolerance;
    const bool small_move = options.residual_step_tolerance > 0 && J.rows() > 0 &&
                            std::sqrt((J * delta).squaredNorm() / double(J.rows())) < options.residual_step_tolerance;
    if (small_step || small_move) {
      out.converged = true;
      return out;
    }
  }
  return out;
}

}  // namespace homing::core
