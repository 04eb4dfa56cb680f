#include "rover_peers.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace homing::scenarios {
namespace {

cv::Mat ToBgr8(const cv::Mat& grey32) {
  cv::Mat grey, bgr;
  grey32.convertTo(grey, CV_8U, 255.0);
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);  // both trackers' default features expect colour
  return bgr;
}

// Defaults are the library's own; "tuned" settings fit grey, low-contrast natural
// texture: grey and HOG features only (no colour names, no colour segmentation) and,
// for KCF, no resizing of a small box.
cv::Ptr<cv::Tracker> MakeTracker(const RoverPeerConfig& c) {
  if (c.type == "csrt") {
    cv::TrackerCSRT::Params p;
    if (c.tuned) p.use_color_names = false, p.use_rgb = false, p.use_segmentation = false, p.use_gray = true;
    return cv::TrackerCSRT::create(p);
  }
  cv::TrackerKCF::Params p;
  if (c.tuned) p.desc_pca = 0, p.desc_npca = cv::TrackerKCF::GRAY, p.compress_feature = false, p.resize = false;
  return cv::TrackerKCF::create(p);
}

}  // namespace

std::expected<PeerTracker, std::string> PeerTracker::Create(const RoverPeerConfig& config, const cv::Mat& first_left,
                                                            const core::Vec2& designated_px) {
  if (config.type != "csrt" && config.type != "kcf")
    return std::unexpected(fmt::format("unknown peer type '{}' (one of: csrt, kcf)", config.type));
  const int x0 = static_cast<int>(std::lround(designated_px.x())) - config.box_px / 2;
  const int y0 = static_cast<int>(std::lround(designated_px.y())) - config.box_px / 2;
  const cv::Rect box(x0, y0, config.box_px, config.box_px);
  if ((box & cv::Rect(0, 0, first_left.cols, first_left.rows)) != box)
    return std::unexpected(std::string("the peer's box leaves the first image"));
  auto tracker = MakeTracker(config);
  try {
    tracker->init(ToBgr8(first_left), box);
  } catch (const cv::Exception& e) {
    return std::unexpected(fmt::format("the peer's init() threw: {}", e.what()));
  }
  const core::Vec2 centre(x0 + 0.5 * (config.box_px - 1), y0 + 0.5 * (config.box_px - 1));
  return PeerTracker(tracker, designated_px - centre, designated_px);
}

tracker::target::VisualTargetUpdate PeerTracker::Update(const cv::Mat& left) {
  tracker::target::VisualTargetUpdate u;
  u.predicted_px = last_px_;
  cv::Rect box;
  bool found = false;
  std::string thrown;
  try {
    found = tracker_->update(ToBgr8(left), box);
  } catch (const cv::Exception& e) {
    thrown = e.what();  // a peer's internal failure is its loss, not the campaign's
  }
  if (found) last_px_ = core::Vec2(box.x + 0.5 * (box.width - 1), box.y + 0.5 * (box.height - 1)) + offset_px_;
  status_ = core::UpdateTrackerStatus(status_, found);
  u.target_found = found;
  u.status = status_;
  u.left_px = last_px_;
  u.loss = found ? "" : thrown.empty() ? "the peer's update() reported a loss" : "the peer's update() threw: " + thrown;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  u.p_c = u.p_s = core::Vec3::Constant(nan);  // 2-D only
  return u;
}

}  // namespace homing::scenarios
