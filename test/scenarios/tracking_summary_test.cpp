#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <opencv2/imgproc.hpp>

#include "homing/scenarios/overlay.hpp"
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

// The recovery counts: a loss, FAILED, a re-acquisition that took two frames; the frames
// within seed 004's bar and C2; the accuracy goal fails on one tracked frame beyond the bar.
TEST(TrackingSummary, CountsLossesReacquisitionsAndFramesWithinTheBars) {
  std::vector<FrameRecord> frames{Frame(true, 0.1, 1.0),  Frame(false, 0.0, 1.0), Frame(false, 0.0, 1.0),
                                  Frame(false, 0.0, 1.0), Frame(false, 0.0, 1.0), Frame(true, 0.3, 1.0),
                                  Frame(true, 0.2, 1.0)};
  frames[3].state = frames[4].state = FrameState::kFailed;
  frames[4].reacquiring = frames[5].reacquiring = true;
  frames[5].reacquired = true;
  frames[6].state = FrameState::kUncertain;
  auto j = TrackingSummaryJson(frames);
  EXPECT_EQ(j["lost_frames"], 2);
  EXPECT_EQ(j["failed_frames"], 2);
  EXPECT_EQ(j["reacquisitions"], 1);
  EXPECT_EQ(j["reacquisition_frames"], 2);
  EXPECT_FALSE(j["tracked_start_to_end"].get<bool>());  // it was FAILED on the way
  EXPECT_EQ(j["frames_within_seed_bar"], 3);            // z 0.1, 0.3, 0.2 % < 0.5 %
  EXPECT_EQ(j["frames_within_c2"], 2);                  // z < 0.25 %
  EXPECT_EQ(j["uncertain_within_seed_bar_frames"], 1);
  EXPECT_TRUE(MeetsSeedAccuracy(frames));
  frames[6].err_pct[2] = 0.6;  // beyond seed 004's z bar
  EXPECT_FALSE(MeetsSeedAccuracy(frames));
  j = TrackingSummaryJson({Frame(true, 0.1, 1.0), Frame(false, 0.0, 1.0), Frame(true, 0.1, 1.0)});
  EXPECT_TRUE(j["tracked_start_to_end"].get<bool>());
}

// The overlay's caption fits the frame: wrapped at its fields (a field wider than the frame
// at its words), each line within the width, nothing lost.
TEST(OverlayCaption, WrapsAtItsFieldsToFitTheFrame) {
  const std::string caption = "t 0.0 s  d 1.560 m  first_translation  far  NORMAL  err 0.000% -0.013% 0.090% 0.05 deg";
  for (const int width : {320, 640, 2000}) {
    const auto lines = CaptionLines(caption, width);
    std::string joined;
    for (const auto& l : lines) {
      int baseline = 0;
      if (lines.size() > 1) {
        EXPECT_LE(cv::getTextSize(l, cv::FONT_HERSHEY_SIMPLEX, 0.5, 3, &baseline).width, width - 16);
      }
      joined += l;
    }
    std::string letters = caption;
    std::erase(letters, ' ');
    std::erase(joined, ' ');
    EXPECT_EQ(joined, letters) << width;
    if (width == 2000) {
      EXPECT_EQ(lines.size(), 1u);
    }
    if (width == 320) {
      EXPECT_GE(lines.size(), 3u);
    }
  }
}

}  // namespace
}  // namespace homing::scenarios
