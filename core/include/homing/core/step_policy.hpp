#pragma once
// How far to move before the next stop. Seed 000 section 5.1: the step is bounded by
// (1) the visual tracker's allowed change of the target's image, (2) the navigator's
// safe step and (3) the pose estimator's step before it must stop to null its IMU
// biases. Seed 001 section 5.4: the tracker's bound is 10 % of the target distance in
// any direction (1 m at 10 m, 20 cm at 2 m), which keeps the template magnification
// near 1 / (1 - 0.1) = 1.11 and a sideways azimuth change below 0.1 rad.
#include <expected>

#include <limits>
#include <string>
#include <string_view>
#include "homing/core/input_error.hpp"

namespace homing::core {

enum class StepLimit { kTracker, kNavigator, kPoseEstimator, kGoal };
std::string_view ToString(StepLimit limit);

struct StepPolicy {
  double tracker_fraction_of_distance = 0.10;  // seed 001 section 5.4
  double navigator_max_step_m = std::numeric_limits<double>::infinity();
  double pose_estimator_max_step_m = std::numeric_limits<double>::infinity();

  std::expected<void, core::InputError> Validate() const;
};

struct StepDecision {
  double step_m = 0.0;
  StepLimit limited_by = StepLimit::kTracker;
};

// The step toward the target from distance_to_target_m, never past goal_distance_m.
StepDecision NextStep(const StepPolicy& policy, double distance_to_target_m, double goal_distance_m);

// Template magnification after a straight step of a fraction f of the distance:
// D_old / D_new = 1 / (1 - f) (seed 001 eq. 6).
double MagnificationAfterStep(double fraction_of_distance);

// When the approach is over: within tolerance_m of the goal distance.
struct ExitCriterion {
  double goal_distance_m = 2.0;
  double tolerance_m = 0.01;

  std::expected<void, core::InputError> Validate() const;
  bool Reached(double distance_to_target_m) const { return distance_to_target_m <= goal_distance_m + tolerance_m; }
};

}  // namespace homing::core
