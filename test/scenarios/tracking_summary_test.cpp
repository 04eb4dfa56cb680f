#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "homing/scenarios/tracking_loop.hpp"

namespace homing::scenarios {
namespace {

FrameRecord Frame(bool tracked, double err_z_pct, double ms) {
  FrameRecord f;
  f.tracked = tracked;
  f.state = tracked ? FrameState::kNormal : FrameState::kLost;
  f.truth = Truth::Pose(core::SE3());
  f.err_pct[2] = err_z_pct;
  f.track_ms = ms;
  return f;
}

// The statistics are the tracked frames': an untracked frame's pose is no estimate, so its
// error and its time stay out, and the untracked count stands beside them.
TEST(TrackingSummary, StatisticsAreOverTheTrackedFramesOnly) {
  const auto j = TrackingSummaryJson({Frame(true, 0.1, 2.0), Frame(false, 900.0, 0.1), Frame(true, -0.3, 4.0)});
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["tracked_frames"], 2);
  EXPECT_EQ(j["untracked_frames"], 1);
  EXPECT_DOUBLE_EQ(j["error"]["z_pct"]["max"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["error"]["z_pct"]["mean"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["ms_per_frame"]["mean"].get<double>(), 3.0);
}

// With no tracked frame there are no error statistics to pass a target with.
TEST(TrackingSummary, ARunWithoutATrackedFrameHasNoErrorStatistics) {
  const auto j = TrackingSummaryJson({Frame(false, 1e-13, 0.1), Frame(false, 1049.0, 0.1)});
  EXPECT_EQ(j["tracked_frames"], 0);
  EXPECT_EQ(j["untracked_frames"], 2);
  EXPECT_FALSE(j.contains("error"));
  EXPECT_FALSE(j.contains("ms_per_frame"));
  EXPECT_EQ(j["false_confident_frames"], 0);
}

}  // namespace
}  // namespace homing::scenarios
