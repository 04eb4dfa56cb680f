#pragma once
// The one optimizer every modality feeds (M3T's design): it stacks the modalities'
// residuals, weights each block with its own M-estimator and MAD scale, and solves for
// the pose by robust Levenberg-Marquardt through core::SolveIrls (virtual visual
// servoing, at most K iterations). It does not know which modality spoke.
#include <span>

#include "homing/core/se3.hpp"
#include "homing/core/types.hpp"
#include "homing/tracker/residual_block.hpp"

namespace homing::tracker {

// The solved pose of the blocks' frame in the camera's: cMo for a model, the previous
// rig's frame in the current one (r1Mr0) for VO's motion.
struct PoseSolution {
  core::SE3 pose;
  core::Mat6 covariance = core::Mat6::Zero();  // of the left perturbation (v, w), camera frame
  double residual_rms = 0.0;                   // weighted, at the last linearisation (px for image modalities)
  int iterations = 0;
  bool converged = false;
  bool failed = false;  // a non-finite step or no usable residuals: the pose is the last finite one
  int used_residuals = 0;
};

// Set fields by name (designated initializers): a bare {} would value-initialise
// free_dof to all-false rather than take its default.
struct PoseOptimizerOptions {
  int max_iterations = 5;        // K
  double convergence_px = 1e-3;  // converged when a step moves the residuals by less (rms)
  // The twist components solved for (v then w, camera frame); the others stay fixed
  // (coarse pyramid levels solve only the image-plane motion).
  Eigen::Matrix<bool, 6, 1> free_dof = Eigen::Matrix<bool, 6, 1>::Constant(true);
};

// Refines cMo from the blocks' frozen correspondences. Fewer than 6 residuals in
// all: no update (iterations 0).
PoseSolution OptimizePose(std::span<const ResidualBlock* const> modalities, const core::SE3& cMo,
                          const PoseOptimizerOptions& options = {});

}  // namespace homing::tracker
