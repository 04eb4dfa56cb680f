#pragma once
// OpenCV contrib's CSRT and KCF trackers as the rover campaign's peers (private to
// scenarios/, never part of homing's pipeline): they get the same left images as
// homing's configurations, 8-bit, and the designated pixel as a box; they cannot take the
// pose estimate's prediction or a stereo pair (their API has no slot for either), so
// they track in 2-D only. Their loss (update() returns false) drives the same fault
// state machine as homing's (LOST, then FAILED after N updates).
#include <expected>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/tracking.hpp>

#include "homing/core/tracker_state.hpp"
#include "homing/scenarios/rover_campaign.hpp"
#include "homing/tracker/target/visual_target_tracker.hpp"

namespace homing::scenarios {

class PeerTracker {
 public:
  // Starts on the first left image (grey CV_32F in [0, 1]) with a box of config.box_px
  // centred on the designated pixel.
  static std::expected<PeerTracker, std::string> Create(const RoverPeerConfig& config, const cv::Mat& first_left,
                                                        const core::Vec2& designated_px);
  // One update: the box's centre (plus the designation's offset in it) as the 2-D
  // estimate; no 3-D (p_c stays NaN).
  tracker::target::VisualTargetUpdate Update(const cv::Mat& left);

 private:
  PeerTracker(cv::Ptr<cv::Tracker> tracker, const core::Vec2& offset_px, const core::Vec2& px)
      : tracker_(std::move(tracker)), offset_px_(offset_px), last_px_(px) {}
  cv::Ptr<cv::Tracker> tracker_;
  core::Vec2 offset_px_;  // designated pixel minus the box's centre
  core::Vec2 last_px_;
  core::TrackerStatus status_;
};

}  // namespace homing::scenarios
