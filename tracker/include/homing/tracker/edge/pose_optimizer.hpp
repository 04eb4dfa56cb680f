#pragma once
// The optimiser that every modality feeds (M3T's design): it only sums the modalities'
// robustly weighted normal equations and solves for the pose; it does not know which
// modality spoke. Virtual visual servoing, Gauss-Newton, at most K iterations.
#include <vector>

#include "homing/core/robust_weights.hpp"
#include "homing/core/se3.hpp"
#include "homing/tracker/edge/edge_modality.hpp"

namespace homing::tracker::edge {

struct PoseSolution {
  core::SE3 cMo;
  core::Mat6 covariance = core::Mat6::Zero();  // of the left perturbation (v, w), camera frame
  double residual_rms_px = 0.0;                // weighted, at the last iteration
  int iterations = 0;
  bool converged = false;
  int used_sites = 0;
};

// Refines cMo from the modalities' frozen correspondences. `free_dof` (v then w, camera
// frame) selects the twist components solved for; the others stay fixed (the coarse
// pyramid levels solve only the image-plane motion, which small images do determine).
PoseSolution OptimizePose(const std::vector<EdgeModality*>& modalities, const core::PinholeCamera& camera,
                          const core::SE3& cMo, int max_iterations, double convergence_px,
                          const Eigen::Matrix<bool, 6, 1>& free_dof = Eigen::Matrix<bool, 6, 1>::Constant(true));

}  // namespace homing::tracker::edge
