#pragma once
// The rover kinds' peers (never part of homing's pipeline):
// OpenCV contrib's CSRT and KCF, and any registered type (ViSP's template tracker). They
// get the same left images as homing's configurations, 8-bit, and the designated pixel;
// they cannot take the pose estimate's prediction or a stereo pair (their APIs have no
// slot for either), so they track in 2-D only. Their loss drives the same fault state
// machine as homing's (LOST, then FAILED after N updates).
#include <expected>
#include <string>

#include <opencv2/core.hpp>

#include "homing/core/tracker_state.hpp"
#include "homing/scenarios/rover.hpp"
#include "homing/tracker/target/visual_target_tracker.hpp"

namespace homing::scenarios {

class PeerTracker {
 public:
  // Starts on the first left image (grey CV_32F in [0, 1]) at the designated pixel.
  static std::expected<PeerTracker, std::string> Create(const RoverPeerConfig& config, const cv::Mat& first_left,
                                                        const core::Vec2& designated_px);
  // One update: the peer's new pixel as the 2-D estimate; no 3-D (p_c stays NaN).
  tracker::target::VisualTargetUpdate Update(const cv::Mat& left);

 private:
  PeerTracker(RoverPeerStep step, const core::Vec2& px) : step_(std::move(step)), last_px_(px) {}
  RoverPeerStep step_;
  core::Vec2 last_px_;
  core::TrackerStatus status_;
};

}  // namespace homing::scenarios
