#pragma once
// What the one optimizer (pose_optimizer.hpp) needs of a source of pose information: its
// residuals and their Jacobian at a pose, its robust estimator and its standard deviation
// (M3T's split). A frame-to-frame modality of the model tracker (modality.hpp) is one;
// so is a block built once from given correspondences (VO's stereo motion), which has no
// per-frame lifecycle at all.
#include <string_view>

#include <Eigen/Core>

#include "homing/core/robust_weights.hpp"
#include "homing/core/se3.hpp"

namespace homing::tracker {

using PoseJacobian = Eigen::Matrix<double, Eigen::Dynamic, 6>;

class ResidualBlock {
 public:
  virtual ~ResidualBlock() = default;

  virtual std::string_view Name() const = 0;
  // Residuals at cMo and their Jacobian with respect to a left perturbation of cMo,
  // cMo' = exp(delta) cMo with delta = (v, w) in the camera frame. The rows are the same
  // correspondences at any pose (CorrespondenceCount() of them); a row that has no
  // value there (a point gone behind the camera) is NaN with a zero Jacobian row: the
  // optimizer gives it no weight, and rejects a step that would lose a weighted row.
  virtual void Linearize(const core::SE3& cMo, Eigen::VectorXd& residuals, PoseJacobian& jacobian) const = 0;
  // The robust estimator of this block's residuals (its own units and scale).
  virtual const core::MEstimatorParams& Estimator() const = 0;
  // The standard deviation of one residual (its units; model error included): the
  // optimizer weights this block by 1 / sigma^2 (M3T's standard deviations), so blocks
  // of different units and reliability combine as a maximum likelihood.
  virtual double StandardDeviation() const = 0;
  // The residual count before robust weighting.
  virtual int CorrespondenceCount() const = 0;
};

}  // namespace homing::tracker
