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
