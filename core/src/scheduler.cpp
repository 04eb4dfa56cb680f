// The stop-and-track scheduler: step policy, exit criterion, tracker state machine.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "homing/core/step_policy.hpp"
#include "homing/core/stop_and_track.hpp"
#include "homing/core/tracker_state.hpp"

namespace homing::core {

std::string_view ToString(StepLimit limit) {
  switch (limit) {
    case StepLimit::kTracker:
      return "tracker";
    case StepLimit::kNavigator:
      return "navigator";
    case StepLimit::kPoseEstimator:
      return "pose_estimator";
    case StepLimit::kGoal:
      return "goal";
  }
  return "unknown";
}

std::expected<void, core::InputError> StepPolicy::Validate() const {
  if (!(tracker_fraction_of_distance > 0.0 && tracker_fraction_of_distance < 1.0)) {
    return std::unexpected(core::FieldError("tracker_fraction_of_distance",
                                            fmt::format("must be in (0, 1) (got {})", tracker_fraction_of_distance)));
  }
  if (!(navigator_max_step_m > 0.0)) {
    return std::unexpected(
        core::FieldError("navigator_max_step_m", fmt::format("must be positive (got {})", navigator_max_step_m)));
  }
  if (!(pose_estimator_max_step_m > 0.0)) {
    return std::unexpected(core::FieldError("pose_estimator_max_step_m",
                                            fmt::format("must be positive (got {})", pose_estimator_max_step_m)));
  }
  return {};
}

StepDecision NextStep(const StepPolicy& policy, double distance_to_target_m, double goal_distance_m) {
  StepDecision d{policy.tracker_fraction_of_distance * distance_to_target_m, StepLimit::kTracker};
  if (policy.navigator_max_step_m < d.step_m) d = {policy.navigator_max_step_m, StepLimit::kNavigator};
  if (policy.pose_estimator_max_step_m < d.step_m) d = {policy.pose_estimator_max_step_m, StepLimit::kPoseEstimator};
  const double to_goal = std::max(0.0, distance_to_target_m - goal_distance_m);
  if (to_goal < d.step_m) d = {to_goal, StepLimit::kGoal};
  return d;
}

double MagnificationAfterStep(double fraction_of_distance) { return 1.0 / (1.0 - fraction_of_distance); }

std::expected<void, core::InputError> ExitCriterion::Validate() const {
  if (!(goal_distance_m >= 0.0 && std::isfinite(goal_distance_m))) {
    return std::unexpected(core::FieldError("goal_distance_m", fmt::format("must be >= 0 (got {})", goal_distance_m)));
  }
  if (!(tolerance_m >= 0.0 && std::isfinite(tolerance_m))) {
    return std::unexpected(core::FieldError("tolerance_m", fmt::format("must be >= 0 (got {})", tolerance_m)));
  }
  return {};
}

std::string_view ToString(TrackerState state) {
  switch (state) {
    case TrackerState::kNormal:
      return "NORMAL";
    case TrackerState::kLost:
      return "LOST";
    case TrackerState::kFailed:
      return "FAILED";
  }
  return "UNKNOWN";
}

TrackerStatus UpdateTrackerStatus(const TrackerStatus& status, bool target_found, const TrackerStateParams& params) {
  switch (status.state) {
    case TrackerState::kFailed:
      return status;  // only ClearTrackerStatus() leaves FAILED
    case TrackerState::kNormal:
      if (target_found) return TrackerStatus{};
      // With N = 0 there is no grace period: a loss is a failure.
      return params.max_lost_updates == 0 ? TrackerStatus{TrackerState::kFailed, 0}
                                          : TrackerStatus{TrackerState::kLost, 0};
    case TrackerState::kLost: {
      if (target_found) return TrackerStatus{};
      const int spent = status.lost_updates + 1;
      if (spent >= params.max_lost_updates) return TrackerStatus{TrackerState::kFailed, spent};
      return TrackerStatus{TrackerState::kLost, spent};
    }
  }
  return status;
}

std::string_view ToString(MissionOutcome outcome) {
  switch (outcome) {
    case MissionOutcome::kReachedGoal:
      return "reached_goal";
    case MissionOutcome::kTrackerFailed:
      return "tracker_failed";
    case MissionOutcome::kCycleLimit:
      return "cycle_limit";
  }
  return "unknown";
}

StopDecision DecideAtStop(const StopAndTrackParams& params, const TrackerStatus& status, const TrackReport& report) {
  if (status.state == TrackerState::kFailed) return {MissionOutcome::kTrackerFailed, {}};
  if (status.state == TrackerState::kNormal && params.exit.Reached(report.distance_to_target_m)) {
    return {MissionOutcome::kReachedGoal, {}};
  }
  return {std::nullopt, NextStep(params.step, report.distance_to_target_m, params.exit.goal_distance_m)};
}

std::expected<void, core::InputError> StopAndTrackParams::Validate() const {
  if (auto ok = step.Validate(); !ok) return std::unexpected(core::Within("step", ok.error()));
  if (auto ok = exit.Validate(); !ok) return std::unexpected(core::Within("exit", ok.error()));
  if (tracker.max_lost_updates < 0) {
    return std::unexpected(
        core::FieldError("tracker.max_lost_updates", fmt::format("must be >= 0 (got {})", tracker.max_lost_updates)));
  }
  if (max_cycles < 1)
    return std::unexpected(core::FieldError("max_cycles", fmt::format("must be >= 1 (got {})", max_cycles)));
  return {};
}

}  // namespace homing::core
