// The stop-and-track scheduler: step policy (seed 000 section 5.1, seed 001 section
// 5.4), the tracker state machine (seed 001 section 4.6) and the loop itself.
#include <gtest/gtest.h>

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
  EXPECT_NE(p.Validate().error().find("tracker_fraction_of_distance"), std::string::npos);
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

// A 1-D approach with a scripted tracker: found except at the listed stops.
struct ScriptedMission {
  double distance_m = 10.0;
  std::vector<int> lost_at;
  int stop = -1;
  std::vector<double> steps;
  void Acquire() { ++stop; }
  TrackReport Track() {
    const bool lost = std::find(lost_at.begin(), lost_at.end(), stop) != lost_at.end();
    return {!lost, distance_m};
  }
  void Act(double step_m) {
    steps.push_back(step_m);
    distance_m -= step_m;
  }
  void EstimatePose() {}
};

TEST(StopAndTrack, ReachesTheGoalInGeometricSteps) {
  ScriptedMission m;
  StopAndTrackParams p;
  const StopAndTrackLog log = RunStopAndTrack(m, p);
  EXPECT_EQ(log.outcome, MissionOutcome::kReachedGoal);
  // 10 m * 0.9^k reaches 2 m after ceil(log(0.2)/log(0.9)) = 16 steps, the last one cut at the goal.
  EXPECT_EQ(m.steps.size(), 16u);
  EXPECT_NEAR(m.distance_m, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.steps.front(), 1.0);
  EXPECT_EQ(log.cycles.back().step.step_m, 0.0);
}

TEST(StopAndTrack, KeepsDrivingWhileLostAndAbortsOnFailure) {
  ScriptedMission m;
  m.lost_at = {3, 4};
  StopAndTrackParams p;
  StopAndTrackLog log = RunStopAndTrack(m, p);
  EXPECT_EQ(log.outcome, MissionOutcome::kReachedGoal);
  EXPECT_EQ(log.cycles[3].status.state, TrackerState::kLost);
  EXPECT_EQ(log.cycles[5].status.state, TrackerState::kNormal);

  ScriptedMission failing;
  failing.lost_at = {5, 6, 7};
  log = RunStopAndTrack(failing, p);
  EXPECT_EQ(log.outcome, MissionOutcome::kTrackerFailed);
  EXPECT_EQ(log.cycles.size(), 8u);
  EXPECT_EQ(failing.steps.size(), 7u);  // no step after the failure
}

TEST(StopAndTrack, APredictedDistanceNeverEndsTheApproach) {
  ScriptedMission m;
  m.distance_m = 2.2;
  m.lost_at = {1};  // at stop 1 the distance 2.0 would satisfy the exit, but it is predicted
  StopAndTrackParams p;
  const StopAndTrackLog log = RunStopAndTrack(m, p);
  EXPECT_EQ(log.outcome, MissionOutcome::kReachedGoal);
  EXPECT_EQ(log.cycles.size(), 3u);
  EXPECT_EQ(log.cycles[1].status.state, TrackerState::kLost);
}

TEST(StopAndTrack, CycleLimit) {
  ScriptedMission m;
  StopAndTrackParams p;
  p.max_cycles = 3;
  EXPECT_EQ(RunStopAndTrack(m, p).outcome, MissionOutcome::kCycleLimit);
  p.max_cycles = 0;
  EXPECT_FALSE(p.Validate());
}

}  // namespace
}  // namespace homing::core
