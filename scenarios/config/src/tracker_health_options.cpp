#include "homing/scenarios/tracker_health_options.hpp"

#include "homing/scenarios/homing_try.hpp"

namespace homing::scenarios {

std::expected<void, core::InputError> ReadTrackerHealth(const YamlFields& tracker, TrackerHealthOptions& options) {
  auto health = tracker.Child("health");
  if (!health) return std::unexpected(health.error());
  HOMING_TRY(health->AllowOnly({"max_residual_px", "min_residuals", "confident_sigmas", "confident_position_pct",
                                "confident_rotation_deg", "confident_found_fraction", "verify_every_frames",
                                "verify_failures_to_reacquire"}));
  tracker::HealthPolicy& h = options.health;
  HOMING_TRY(health->Read("max_residual_px", h.max_residual_px));
  HOMING_TRY(health->Read("min_residuals", h.min_residuals));
  HOMING_TRY(health->Read("confident_sigmas", h.confident_sigmas));
  HOMING_TRY(health->Read("confident_position_pct", h.confident_position_pct));
  HOMING_TRY(health->Read("confident_rotation_deg", h.confident_rotation_deg));
  HOMING_TRY(health->Read("confident_found_fraction", h.confident_found_fraction));
  HOMING_TRY(health->Read("verify_every_frames", h.verify_every_frames));
  HOMING_TRY(health->Read("verify_failures_to_reacquire", h.verify_failures_to_reacquire));
  if (auto ok = h.Validate(); !ok) return std::unexpected(health->ErrorAtField(ok.error()));
  HOMING_TRY(tracker.Read("max_lost_updates", options.state.max_lost_updates));
  HOMING_TRY(tracker.Read("reacquire", options.reacquire));
  return {};
}

}  // namespace homing::scenarios
