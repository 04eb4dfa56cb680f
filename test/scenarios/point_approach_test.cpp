// The end-to-end rover point approach against ground truth: visual tracking brings
// the target error at 2 m inside seed 001's eq. 5 budget and beats dead reckoning
// from the designation by about an order of magnitude (Table I's claim).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "homing/core/stereo.hpp"
#include "homing/scenarios/point_approach.hpp"

namespace homing::scenarios {
namespace {

TEST(PointApproach, TrackingMeetsTheSeed001BudgetOverACampaign) {
  PointApproachConfig c;
  c.monte_carlo_runs = 60;
  const PointApproachRuns result = RunPointApproachRuns(c);
  const core::ApproachErrorBudget budget =
      core::ComputeApproachErrorBudget(c.baseline_m, c.FocalPx(), c.target_range_m, c.goal_distance_m);
  int within = 0;
  double tracked_ss = 0, untracked_ss = 0;
  for (const auto& run : result.tracked) {
    EXPECT_EQ(run.outcome, core::MissionOutcome::kReachedGoal) << "seed " << run.seed;
    EXPECT_NEAR(run.final_distance_m, c.goal_distance_m, 0.15) << "seed " << run.seed;
    // Eq. 5 is a 3-sigma bound: allow the drift of the 0.2 px noise over the approach (2.5 px, seed 001).
    within += run.final_target_error_m <= budget.TrackingError(2.5);
    tracked_ss += run.final_target_error_m * run.final_target_error_m;
  }
  for (const auto& run : result.untracked) untracked_ss += run.final_target_error_m * run.final_target_error_m;
  EXPECT_GE(within, 57);  // 95 % of 60
  const double improvement = std::sqrt(untracked_ss / tracked_ss);
  EXPECT_GT(improvement, 5.0);
  // The designation error itself follows eq. 1 (3 sigma = 38.8 cm for the navcam at 10 m).
  double designation_ss = 0;
  for (const auto& run : result.tracked) designation_ss += run.designation_error_m * run.designation_error_m;
  const double designation_rms = std::sqrt(designation_ss / result.tracked.size());
  EXPECT_LT(designation_rms, budget.designation_error_m / 3.0 * 1.5);
  EXPECT_GT(designation_rms, budget.designation_error_m / 3.0 * 0.3);
}

TEST(PointApproach, RunsAreDeterministicGivenASeed) {
  PointApproachConfig c;
  const auto a = RunPointApproach(c, 42, true), b = RunPointApproach(c, 42, true);
  EXPECT_EQ(a.final_target_error_m, b.final_target_error_m);
  EXPECT_EQ(a.stops, b.stops);
}

TEST(PointApproach, LosingTheTargetFailsCleanly) {
  PointApproachConfig c;
  c.pixel_noise_px = 40.0;  // stereo garbage: every distance check fails
  c.monte_carlo_runs = 1;
  const auto run = RunPointApproach(c, 3, true);
  EXPECT_EQ(run.outcome, core::MissionOutcome::kTrackerFailed);
  EXPECT_LE(run.stops, 4);
}

TEST(PointApproach, SummaryHasTheDocumentedKeys) {
  PointApproachConfig c;
  c.monte_carlo_runs = 3;
  const auto j = nlohmann::json::parse(PointApproachSummaryJson(RunPointApproachRuns(c)));
  EXPECT_EQ(j["kind"], "point_approach");
  EXPECT_EQ(j["runs"], 3);
  EXPECT_TRUE(j["tracking"]["final_target_error_m"].contains("rms"));
  EXPECT_NEAR(j["seed001_table1_budget_3sigma_m"]["designation"].get<double>(), 0.3875, 1e-3);
}

}  // namespace
}  // namespace homing::scenarios
