// The stop-and-track scheduler: step policy (seed 000 section 5.1, seed 001 section
// 5.4), the tracker state machine (seed 001 section 4.6) and the loop itself.
#include <gtest/gtest.h>
#include <algorithm>
#include <vector>

#include "homing/core/stop_and_track.hpp"

namespace homing::core {
namespace {

TEST(StepPolicy, TenPercentOfTargetDistance) {
  const StepPolicy p;
  EXPECT_DOUBLE_EQ(NextStep(p, 10.0, 2.0).step_m, 1.0);  // "1 m when the rover is 10 m away"
  EXPECT_DOUBLE_EQ(NextStep(p, 2.2, 0.0).step_m, 0.22);
  EXPECT_EQ(NextStep(p, 10.0, 2.0).limited_by, StepLimit::kTracker);
  EXPECT_NEAR(MagnificationAfterStep(0.10), 1.111, 1e-3);  // seed 001 7.2: magnifications 1.09-1.13
}

TEST(StepPolicy, TheSmallestBoundWinsAndTheGoalIsNeverPassed) {
  StepPolicy p;
  p.navigator_max_step_m = 0.8;
  p.pose_estimator_max_step_m = 0.5;
  EXPECT_EQ(NextStep(p, 10.0, 2.0).limited_by, StepLimit::kPoseEstimator);
  EXPECT_DOUBLE_EQ(NextStep(p, 10.0, 2.0).step_m, 0.5);
  p.pose_estimator_max_step_m = 5.0;
  EXPECT_EQ(NextStep(p, 10.0, 2.0).limited_by, StepLimit::kNavigator);
  const StepDecision last = NextStep(p, 2.05, 2.0);
  EXPECT_EQ(last.limited_by, StepLimit::kGoal);
  EXPECT_NEAR(last.step_m, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(NextStep(p, 1.9, 2.0).step_m, 0.0);
  p.tracker_fraction_of_distance = 1.2;
  EXPECT_NE(p.Validate().error().ToString().find("tracker_fraction_of_distance"), std::string::npos);
}

TEST(TrackerState, LostForAtMostNUpdatesThenFailedUntilCleared) {
  TrackerStatus s;
  s = UpdateTrackerStatus(s, false);
  EXPECT_EQ(s.state, TrackerState::kLost);
  s = UpdateTrackerStatus(s, false);
  EXPECT_EQ(s.state, TrackerState::kLost);
  EXPECT_EQ(s.lost_updates, 1);
  s = UpdateTrackerStatus(s, false);  // the N-th (2nd) update after the loss also fails
  EXPECT_EQ(s.state, TrackerState::kFailed);
  s = UpdateTrackerStatus(s, true);  // FAILED stays FAILED
  EXPECT_EQ(s.state, TrackerState::kFailed);
  s = ClearTrackerStatus();
  EXPECT_EQ(s.state, TrackerState::kNormal);
}

TEST(TrackerState, RecoveryWithinNReturnsToNormal) {
  TrackerStatus s;
  s = UpdateTrackerStatus(s, false);
  s = UpdateTrackerStatus(s, false);
  s = UpdateTrackerStatus(s, true);
  EXPECT_EQ(s.state, TrackerState::kNormal);
  EXPECT_EQ(s.lost_updates, 0);
  // A fresh loss gets the full N again.
  s = UpdateTrackerStatus(s, false);
  s = UpdateTrackerStatus(s, false);
  EXPECT_EQ(s.state, TrackerState::kLost);
  // N = 0: no grace.
  EXPECT_EQ(UpdateTrackerStatus(TrackerStatus{}, false, {0}).state, TrackerState::kFailed);
  // N = 4.
  s = TrackerStatus{};
  for (int i = 0; i < 4; ++i) {
    s = UpdateTrackerStatus(s, false, {4});
    EXPECT_EQ(s.state, TrackerState::kLost);
  }
  EXPECT_EQ(UpdateTrackerStatus(s, false, {4}).state, TrackerState::kFailed);
}

// A 1-D approach with a scripted tracker, found except at the listed stops, run the
// way a stop-and-track kind runs it: track, update the status, decide, act.
struct ScriptedApproach {
  double distance_m = 10.0;
  std::vector<int> lost_at;
  std::vector<double> steps;
  std::vector<TrackerStatus> statuses;

  MissionOutcome Run(const StopAndTrackParams& p) {
    TrackerStatus status;
    for (int stop = 0; stop < p.max_cycles; ++stop) {
      const bool lost = std::find(lost_at.begin(), lost_at.end(), stop) != lost_at.end();
      status = UpdateTrackerStatus(status, !lost, p.tracker);
      statuses.push_back(status);
      const StopDecision d = DecideAtStop(p, status, {!lost, distance_m});
      if (d.outcome) {
        EXPECT_EQ(d.step.step_m, 0.0);
        return *d.outcome;
      }
      steps.push_back(d.step.step_m);
      distance_m -= d.step.step_m;
    }
    return MissionOutcome::kCycleLimit;
  }
};

TEST(StopAndTrack, ReachesTheGoalInGeometricSteps) {
  ScriptedApproach m;
  EXPECT_EQ(m.Run({}), MissionOutcome::kReachedGoal);
  // 10 m * 0.9^k reaches 2 m after ceil(log(0.2)/log(0.9)) = 16 steps, the last one cut at the goal.
  EXPECT_EQ(m.steps.size(), 16u);
  EXPECT_NEAR(m.distance_m, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.steps.front(), 1.0);
}

TEST(StopAndTrack, KeepsDrivingWhileLostAndAbortsOnFailure) {
  ScriptedApproach m;
  m.lost_at = {3, 4};
  EXPECT_EQ(m.Run({}), MissionOutcome::kReachedGoal);
  EXPECT_EQ(m.statuses[3].state, TrackerState::kLost);
  EXPECT_EQ(m.statuses[5].state, TrackerState::kNormal);

  ScriptedApproach failing;
  failing.lost_at = {5, 6, 7};
  EXPECT_EQ(failing.Run({}), MissionOutcome::kTrackerFailed);
  EXPECT_EQ(failing.statuses.size(), 8u);
  EXPECT_EQ(failing.steps.size(), 7u);  // no step after the failure
}

TEST(StopAndTrack, APredictedDistanceNeverEndsTheApproach) {
  ScriptedApproach m;
  m.distance_m = 2.2;
  m.lost_at = {1};  // at stop 1 the distance 2.0 would satisfy the exit, but it is predicted
  EXPECT_EQ(m.Run({}), MissionOutcome::kReachedGoal);
  EXPECT_EQ(m.statuses.size(), 3u);
  EXPECT_EQ(m.statuses[1].state, TrackerState::kLost);
}

TEST(StopAndTrack, CycleLimit) {
  ScriptedApproach m;
  StopAndTrackParams p;
  p.max_cycles = 3;
  EXPECT_EQ(m.Run(p), MissionOutcome::kCycleLimit);
  p.max_cycles = 0;
  EXPECT_FALSE(p.Validate());
}

}  // namespace
}  // namespace homing::core
