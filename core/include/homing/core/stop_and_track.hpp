#pragma once
// The stop-and-track decision that the rover and the chaser both make (seed 000 section 5,
// seed 001 section 4.1): at each stop the images are acquired and the target tracked;
// then, unless the goal is reached or the tracker has failed, a step is chosen, the
// vehicle acts, and the pose estimate predicts the target for the next stop. The frame
// loop itself is scenarios::RunTrackingLoop, shared by every run kind; a stop-and-track
// kind calls DecideAtStop from its Act.
#include <expected>
#include <optional>
#include <string>

#include "homing/core/input_error.hpp"
#include "homing/core/step_policy.hpp"
#include "homing/core/tracker_state.hpp"

namespace homing::core {

// What a mission's tracker reports at a stop.
struct TrackReport {
  bool target_found = false;
  // Best estimate of the distance to the target: measured when found, predicted from
  // the pose estimate when not.
  double distance_to_target_m = 0.0;
};

struct StopAndTrackParams {
  StepPolicy step;
  ExitCriterion exit;
  TrackerStateParams tracker;
  int max_cycles = 500;

  std::expected<void, core::InputError> Validate() const;
};

enum class MissionOutcome { kReachedGoal, kTrackerFailed, kCycleLimit };
std::string_view ToString(MissionOutcome outcome);

struct StopDecision {
  std::optional<MissionOutcome> outcome;  // the approach ends at this stop
  StepDecision step;                      // otherwise the step to take (zero when it ends)
};

// The decision after tracking at a stop, given the tracker's updated fault-protection
// status (seed 001 Fig. 6): FAILED ends the approach; only a measured distance (NORMAL)
// may end it at the goal, never a predicted one; otherwise the step of seed 000 5.1.
StopDecision DecideAtStop(const StopAndTrackParams& params, const TrackerStatus& status, const TrackReport& report);

}  // namespace homing::core
