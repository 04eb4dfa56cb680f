#pragma once
// Iteratively reweighted least squares: robust Gauss-Newton or Levenberg-Marquardt on
// any problem that gives residuals and a Jacobian at a state and can retract a step
// onto its manifold (a vector space, SE(3), ...). The weights come from
// robust_weights.hpp and are recomputed at every iteration.
#include <fmt/format.h>
#include <cmath>
#include <concepts>
#include <expected>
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

struct IrlsOptions {
  int max_iterations = 30;
  bool levenberg_marquardt = true;  // false: plain Gauss-Newton steps
  double initial_damping = 1e-3;    // LM lambda, relative to diag(J^T W J)
  double step_tolerance = 1e-10;    // converged when |delta| falls below this
  double cost_tolerance = 1e-14;    // ... or the relative cost decrease does
  bool robust = true;               // false: all weights 1 (ordinary least squares)
  MEstimatorParams estimator;

  std::expected<void, std::string> Validate() const {
    if (max_iterations < 1) return std::unexpected(fmt::format("max_iterations must be >= 1 (got {})", max_iterations));
    if (!(initial_damping >= 0))
      return std::unexpected(fmt::format("initial_damping must be >= 0 (got {})", initial_damping));
    if (!(step_tolerance > 0))
      return std::unexpected(fmt::format("step_tolerance must be > 0 (got {})", step_tolerance));
    return estimator.Validate();
  }
};

template <typename State>
struct IrlsResult {
  State x;
  int iterations = 0;
  bool converged = false;
  double cost = 0.0;              // 1/2 sum w r^2 at x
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
}  // namespace irls_detail

template <LeastSquaresProblem P>
IrlsResult<typename P::State> SolveIrls(const P& problem, typename P::State x0, const IrlsOptions& options = {}) {
  using State = typename P::State;
  IrlsResult<State> out;
  out.x = std::move(x0);
  Eigen::VectorXd r, r_try;
  Eigen::MatrixXd J, J_try;
  double lambda = options.initial_damping;
  for (int it = 0; it < options.max_iterations; ++it) {
    problem.Evaluate(out.x, r, J);
    if (options.robust) {
      RobustWeights rw = ComputeRobustWeights(r, options.estimator);
      out.weights = std::move(rw.weights);
      out.scale = rw.scale;
    } else {
      out.weights = Eigen::VectorXd::Ones(r.size());
      out.scale = std::sqrt(r.squaredNorm() / std::max<Eigen::Index>(1, r.size() - J.cols()));
    }
    irls_detail::SanitiseRows(r, J, out.weights);
    const Eigen::MatrixXd H = J.transpose() * out.weights.asDiagonal() * J;
    const Eigen::VectorXd g = J.transpose() * (out.weights.array() * r.array()).matrix();
    out.cost = irls_detail::WeightedCost(r, out.weights);
    out.normal_matrix = H;
    out.iterations = it + 1;
    Eigen::VectorXd delta;
    bool accepted = false;
    if (!options.levenberg_marquardt) {
      delta = -H.ldlt().solve(g);
      out.x = problem.Retract(out.x, delta);
      accepted = true;
    } else {
      for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
        Eigen::MatrixXd A = H;
        A.diagonal() += lambda * H.diagonal() + Eigen::VectorXd::Constant(H.rows(), 1e-12);
        delta = -A.ldlt().solve(g);
        State x_try = problem.Retract(out.x, delta);
        problem.Evaluate(x_try, r_try, J_try);
        const double cost_try = irls_detail::WeightedCost(r_try, out.weights);
        if (cost_try <= out.cost) {
          const double decrease = out.cost - cost_try;
          out.x = std::move(x_try);
          lambda = std::max(lambda / 10.0, 1e-12);
          accepted = true;
          if (decrease <= options.cost_tolerance * std::max(out.cost, 1e-300)) {
            out.converged = true;
            return out;
          }
        } else {
          lambda = std::max(lambda * 10.0, 1e-9);
        }
      }
      if (!accepted) {  // no step lowers the cost: at a minimum to numerical precision
        out.converged = true;
        return out;
      }
    }
    if (!delta.allFinite()) return out;
    if (delta.norm() < options.step_tolerance) {
      out.converged = true;
      return out;
    }
  }
  return out;
}

}  // namespace homing::core
