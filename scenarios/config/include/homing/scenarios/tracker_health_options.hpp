#pragma once
// The model tracker's health as a rendezvous scenario gives it under `tracker:`: the loss
// and UNCERTAIN thresholds of the health policy, the state machine's N and re-acquisition.
// Every rendezvous kind reads the same fields, so one tracker configuration runs them all.
#include <expected>

#include "homing/core/input_error.hpp"
#include "homing/core/tracker_state.hpp"
#include "homing/scenarios/yaml_fields.hpp"
#include "homing/tracker/health_policy.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::scenarios {

struct TrackerHealthOptions {
  tracker::HealthPolicy health;    // tracker.health
  core::TrackerStateParams state;  // tracker.max_lost_updates
  bool reacquire = true;           // tracker.reacquire (model_tracker.hpp)

  void ApplyTo(tracker::ModelTrackerConfig& config) const {
    config.health = health;
    config.state = state;
    config.reacquire = reacquire;
  }
};

// The keys of `tracker:` this reads, for the kind's AllowOnly.
inline constexpr const char* kTrackerHealthKeys[] = {"health", "max_lost_updates", "reacquire"};

// tracker: {health: {max_residual_px, min_residuals, confident_sigmas, confident_position_pct,
// confident_rotation_deg, verify_every_frames, verify_failures_to_reacquire}, max_lost_updates,
// reacquire}, from the tracker block itself.
std::expected<void, core::InputError> ReadTrackerHealth(const YamlFields& tracker, TrackerHealthOptions& options);

}  // namespace homing::scenarios
