#pragma once
// The stop-and-track loop that the rover and the chaser both run (seed 000 section 5,
// seed 001 section 4.1): at each stop acquire images, track the target, then, unless
// the goal is reached or the tracker has failed, choose a step, act, and estimate the
// new pose (which predicts the target for the next stop).
#include <concepts>
#include <expected>
#include <string>
#include <vector>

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

template <typename M>
concept StopAndTrackMission = requires(M& m, double step_m) {
  { m.Acquire() } -> std::same_as<void>;
  { m.Track() } -> std::same_as<TrackReport>;
  { m.Act(step_m) } -> std::same_as<void>;
  { m.EstimatePose() } -> std::same_as<void>;
};

struct StopAndTrackParams {
  StepPolicy step;
  ExitCriterion exit;
  TrackerStateParams tracker;
  int max_cycles = 500;

  std::expected<void, std::string> Validate() const;
};

struct CycleRecord {
  int cycle = 0;
  TrackReport report;
  TrackerStatus status;
  StepDecision step;  // zero on the last cycle
};

enum class MissionOutcome { kReachedGoal, kTrackerFailed, kCycleLimit };
std::string_view ToString(MissionOutcome outcome);

struct StopAndTrackLog {
  MissionOutcome outcome = MissionOutcome::kCycleLimit;
  std::vector<CycleRecord> cycles;
};

template <StopAndTrackMission M>
StopAndTrackLog RunStopAndTrack(M& mission, const StopAndTrackParams& params) {
  StopAndTrackLog log;
  TrackerStatus status;
  for (int cycle = 0; cycle < params.max_cycles; ++cycle) {
    mission.Acquire();
    CycleRecord record{cycle, mission.Track(), {}, {}};
    status = UpdateTrackerStatus(status, record.report.target_found, params.tracker);
    record.status = status;
    if (status.state == TrackerState::kFailed) {
      log.cycles.push_back(record);
      log.outcome = MissionOutcome::kTrackerFailed;
      return log;
    }
    // Only a measured distance may end the approach, never a predicted one.
    if (status.state == TrackerState::kNormal && params.exit.Reached(record.report.distance_to_target_m)) {
      log.cycles.push_back(record);
      log.outcome = MissionOutcome::kReachedGoal;
      return log;
    }
    record.step = NextStep(params.step, record.report.distance_to_target_m, params.exit.goal_distance_m);
    log.cycles.push_back(record);
    mission.Act(record.step.step_m);
    mission.EstimatePose();
  }
  log.outcome = MissionOutcome::kCycleLimit;
  return log;
}

}  // namespace homing::core
