#pragma once
// The model tracker's one health policy: from the optimizer's solution and what every
// modality of the band reported (modality.hpp), whether the frame is tracked, and whether
// its own covariance vouches for an accuracy bound. It reads no modality's state.
#include <expected>
#include <span>
#include <string>
#include <string_view>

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
  // sqrt(tr cov_w) in degrees. 0: off. This and confident_found_fraction are fitted on the
  // tuning split's satellites (scripts/fit_health.py).
  double confident_sigmas = 3.0;
  double confident_position_pct = 1.0;
  double confident_rotation_deg = 2.0;
  // ... or when a modality that anchors the pose found less than this fraction of its
  // observable correspondences (a band's line model that no longer fits the view). 0: off.
  double confident_found_fraction = 0.5;
  // While tracking, every this many frames the pose is checked against the image
  // (pose_search.hpp, StartCheck::CheckTracked: the edge modality's silhouette half): a
  // pose that fails is UNCERTAIN and checked every frame until one passes; failing
  // verify_failures_to_reacquire frames in a row, the lock is taken for a wrong one and the
  // tracker goes to FAILED (re-acquisition). 0: off. Every frame by default: a check every
  // N-th frame is a latency spike every N-th frame.
  int verify_every_frames = 1;
  int verify_failures_to_reacquire = 15;

  std::expected<void, core::InputError> Validate() const;
};

// Why a frame is not NORMAL (kNone where it is): the first test it failed, in the order
// the tracker runs them; frames.csv's `reason` column.
enum class FrameReason {
  kNone,
  kNoImage,          // no image, no pose to start from, or FAILED with re-acquisition off
  kDiverged,         // the solution is not finite or puts the target behind the camera
  kTooFewFound,      // a modality that anchors the pose missed its own minimum (the found fraction)
  kTooFewResiduals,  // fewer usable residuals than min_residuals
  kResidual,         // the robust residual is above max_residual_px
  kStartChamfer,     // the start check: the visible edges lie off the image's edges
  kStartSilhouette,  // the start check: the image's bright pixels lie off the target
  kUncertain,        // tracked, but the covariance does not vouch for the bound
  kCheckChamfer,     // tracked, but the periodic check finds the visible edges off the image's
  kCheckSilhouette,  // tracked, but the periodic check finds bright pixels off the target
};
std::string_view ToString(FrameReason reason);

// The first loss test the frame fails, kNone where it is tracked: a finite solution in front
// of the camera, enough correspondences and residuals, a robust residual within the policy.
FrameReason JudgeFrame(const HealthPolicy& policy, const PoseSolution& solution, const core::SE3& cMo,
                       std::span<const ModalityReport> reports);

// The band's correspondences suffice: every modality that anchors the pose to the model
// met its own minimum; with none that does (KLT alone), every modality did.
bool CorrespondencesSuffice(std::span<const ModalityReport> reports);

// The covariance does not vouch for the policy's bound, or an anchoring modality found too
// little of what it looked for.
bool Uncertain(const HealthPolicy& policy, const core::Mat6& covariance, const core::SE3& cMo,
               std::span<const ModalityReport> reports);

}  // namespace homing::tracker
