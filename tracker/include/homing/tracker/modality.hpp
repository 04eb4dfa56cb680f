#pragma once
// A modality: one source of pose information for the model-based tracker (M3T's split).
// Each frame the tracker asks every modality of the current model level to find its
// correspondences in the image at the predicted pose, then the one optimizer
// (pose_optimizer.hpp) refines the pose from all of their residuals, each block weighted
// by the modality's own M-estimator and scale; finally each modality learns from the
// refined pose. Adding a modality (edges, KLT points, a depth or VO reprojection term)
// touches neither the optimizer nor the other modalities.
#include <string_view>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "homing/core/robust_weights.hpp"
#include "homing/core/se3.hpp"

namespace homing::tracker {

using PoseJacobian = Eigen::Matrix<double, Eigen::Dynamic, 6>;

class Modality {
 public:
  virtual ~Modality() = default;

  virtual std::string_view Name() const = 0;
  // Finds this frame's correspondences (grey image, CV_32F) for the predicted pose cMo
  // and freezes them for the update iterations that follow.
  virtual void ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) = 0;
  // Residuals at cMo and their Jacobian with respect to a left perturbation of cMo,
  // cMo' = exp(delta) cMo with delta = (v, w) in the camera frame. The rows are the same
  // correspondences at any pose (CorrespondenceCount() of them); a row that has no
  // value there (a point gone behind the camera) is NaN with a zero Jacobian row: the
  // optimizer gives it no weight, and rejects a step that would lose a weighted row.
  virtual void Linearize(const core::SE3& cMo, Eigen::VectorXd& residuals, PoseJacobian& jacobian) const = 0;
  // The robust estimator of this modality's residuals (its own units and scale).
  virtual const core::MEstimatorParams& Estimator() const = 0;
  // The standard deviation of one residual (its units; model error included): the
  // optimizer weights this block by 1 / sigma^2 (M3T's standard deviations), so
  // modalities of different units and reliability combine as a maximum likelihood.
  virtual double StandardDeviation() const = 0;
  // After the pose update: what the modality keeps for the next frame.
  virtual void EndFrame(const cv::Mat& image, const core::SE3& cMo) = 0;
  // Forgets what it learnt from past frames (a re-initialisation or a model switch).
  virtual void Reset() = 0;
  // Correspondences found this frame (the residual count before robust weighting).
  virtual int CorrespondenceCount() const = 0;
};

}  // namespace homing::tracker
