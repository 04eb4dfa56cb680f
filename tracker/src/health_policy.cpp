#include "homing/tracker/health_policy.hpp"

#include <cmath>

namespace homing::tracker {

std::expected<void, core::InputError> HealthPolicy::Validate() const {
  if (!(max_residual_px > 0.0)) return std::unexpected(core::FieldError("max_residual_px", "must be > 0"));
  if (min_residuals < 6) return std::unexpected(core::FieldError("min_residuals", "must be >= 6"));
  if (!(confident_sigmas >= 0.0 && confident_position_pct > 0.0 && confident_rotation_deg > 0.0))
    return std::unexpected(core::FieldError("confident_sigmas", "must be >= 0, the bound's percent and degrees > 0"));
  return {};
}

bool CorrespondencesSuffice(std::span<const ModalityReport> reports) {
  bool any_anchor = false;
  for (const ModalityReport& r : reports) any_anchor = any_anchor || r.anchors_pose;
  bool ok = !reports.empty();
  for (const ModalityReport& r : reports)
    if (r.anchors_pose || !any_anchor) ok = ok && r.enough;
  return ok;
}

bool FrameTracked(const HealthPolicy& policy, const PoseSolution& solution, const core::SE3& cMo,
                  std::span<const ModalityReport> reports) {
  const bool finite = !solution.failed && cMo.translation().allFinite() && cMo.rotation().allFinite() &&
                      solution.covariance.allFinite() && cMo.translation().z() > 0.0;
  return finite && CorrespondencesSuffice(reports) && solution.used_residuals >= policy.min_residuals &&
         solution.residual_rms <= policy.max_residual_px;
}

bool Uncertain(const HealthPolicy& policy, const core::Mat6& covariance, const core::SE3& cMo) {
  if (!(policy.confident_sigmas > 0.0)) return false;
  const double k = policy.confident_sigmas;
  const double position_pct = 100.0 * std::sqrt(covariance.topLeftCorner<3, 3>().trace()) / cMo.translation().norm();
  const double rotation_deg = std::sqrt(covariance.bottomRightCorner<3, 3>().trace()) / core::kDeg;
  return !(k * position_pct <= policy.confident_position_pct && k * rotation_deg <= policy.confident_rotation_deg);
}

}  // namespace homing::tracker
