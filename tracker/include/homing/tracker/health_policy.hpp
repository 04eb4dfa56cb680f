#pragma once
// The model tracker's one health policy: from the optimizer's solution and what every
// modality of the band reported (modality.hpp), whether the frame is tracked, and whether
// its own covariance vouches for an accuracy bound. It reads no modality's state.
#include <expected>
#include <span>
#include <string>

#include "homing/core/input_error.hpp"
#include "homing/core/se3.hpp"
#include "homing/core/types.hpp"
#include "homing/tracker/modality.hpp"
#include "homing/tracker/pose_optimizer.hpp"

namespace homing::tracker {

struct HealthPolicy {
  double max_residual_px = 2.5;  // a robust residual above this is a loss
  int min_residuals = 6;         // fewer usable residuals than this is a loss
  // A tracked pose is uncertain (tracking goes on) when this many standard deviations of
  // its own covariance exceed the bound: sqrt(tr cov_v) in % of the distance or
  // sqrt(tr cov_w) in degrees. 0: off.
  double confident_sigmas = 2.0;
  double confident_position_pct = 1.0;
  double confident_rotation_deg = 2.0;

  std::expected<void, core::InputError> Validate() const;
};

// The band's correspondences suffice: every modality that anchors the pose to the model
// met its own minimum; with none that does (KLT alone), every modality did.
bool CorrespondencesSuffice(std::span<const ModalityReport> reports);

// A finite solution in front of the camera, enough residuals and correspondences, a
// robust residual within the policy.
bool FrameTracked(const HealthPolicy& policy, const PoseSolution& solution, const core::SE3& cMo,
                  std::span<const ModalityReport> reports);

// The covariance does not vouch for the policy's bound.
bool Uncertain(const HealthPolicy& policy, const core::Mat6& covariance, const core::SE3& cMo);

}  // namespace homing::tracker
