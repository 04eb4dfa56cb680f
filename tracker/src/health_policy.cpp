#include "homing/tracker/health_policy.hpp"

#include <cmath>

namespace homing::tracker {

std::expected<void, core::InputError> HealthPolicy::Validate() const {
  if (!(max_residual_px > 0.0)) return std::unexpected(core::FieldError("max_residual_px", "must be > 0"));
  if (min_residuals < 6) return std::unexpected(core::FieldError("min_residuals", "must be >= 6"));
  if (!(confident_sigmas >= 0.0 && confident_position_pct > 0.0 && confident_rotation_deg > 0.0))
    return std::unexpected(core::FieldError("confident_sigmas", "must be >= 0, the bound's percent and degrees > 0"));
  if (!(confident_found_fraction >= 0.0 && confident_found_fraction <= 1.0))
    return std::unexpected(core::FieldError("confident_found_fraction", "must be in [0, 1]"));
  if (verify_every_frames < 0) return std::unexpected(core::FieldError("verify_every_frames", "must be >= 0"));
  if (verify_failures_to_reacquire < 1)
    return std::unexpected(core::FieldError("verify_failures_to_reacquire", "must be >= 1"));
  return {};
}

bool CorrespondencesSuffice(std::span<const ModalityReport> reports) {
  bool any_anchor = false;
  for (const ModalityReport& r : reports) any_anchor = any_anchor || r.anchors_pose;
  bool ok = !reports.empty();
  for (const ModalityReport& r : reports)
    if (r.health_measure && (r.anchors_pose || !any_anchor)) ok = ok && r.enough;
  return ok;
}

std::string_view ToString(FrameReason reason) {
  switch (reason) {
    case FrameReason::kNone:
      return "";
    case FrameReason::kNoImage:
      return "no_image_or_pose";
    case FrameReason::kDiverged:
      return "diverged";
    case FrameReason::kTooFewFound:
      return "too_few_found";
    case FrameReason::kTooFewResiduals:
      return "too_few_residuals";
    case FrameReason::kResidual:
      return "residual";
    case FrameReason::kStartChamfer:
      return "start_chamfer";
    case FrameReason::kStartSilhouette:
      return "start_silhouette";
    case FrameReason::kUncertain:
      return "uncertain";
    case FrameReason::kCheckChamfer:
      return "check_chamfer";
    case FrameReason::kCheckSilhouette:
      return "check_silhouette";
  }
  return "";
}

FrameReason JudgeFrame(const HealthPolicy& policy, const PoseSolution& solution, const core::SE3& cMo,
                       std::span<const ModalityReport> reports) {
  const bool finite = !solution.failed && cMo.translation().allFinite() && cMo.rotation().allFinite() &&
                      solution.covariance.allFinite() && cMo.translation().z() > 0.0;
  if (!finite) return FrameReason::kDiverged;
  if (!CorrespondencesSuffice(reports)) return FrameReason::kTooFewFound;
  if (solution.used_residuals < policy.min_residuals) return FrameReason::kTooFewResiduals;
  if (!(solution.residual_rms <= policy.max_residual_px)) return FrameReason::kResidual;
  return FrameReason::kNone;
}

bool Uncertain(const HealthPolicy& policy, const core::Mat6& covariance, const core::SE3& cMo,
               std::span<const ModalityReport> reports) {
  for (const ModalityReport& r : reports)
    if (r.anchors_pose && r.health_measure && r.candidates > 0 && r.found_fraction < policy.confident_found_fraction)
      return true;
  if (!(policy.confident_sigmas > 0.0)) return false;
  const double k = policy.confident_sigmas;
  const double position_pct = 100.0 * std::sqrt(covariance.topLeftCorner<3, 3>().trace()) / cMo.translation().norm();
  const double rotation_deg = std::sqrt(covariance.bottomRightCorner<3, 3>().trace()) / core::kDeg;
  return !(k * position_pct <= policy.confident_position_pct && k * rotation_deg <= policy.confident_rotation_deg);
}

}  // namespace homing::tracker
