#include "homing/scenarios/rover_peers.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>

namespace homing::scenarios {
namespace {

cv::Mat ToGrey8(const cv::Mat& grey32) {
  cv::Mat grey;
  grey32.convertTo(grey, CV_8U, 255.0);
  return grey;
}

// Defaults are the library's own; "tuned" settings fit grey, low-contrast natural
// texture: grey and HOG features only (no colour names, no colour segmentation) and,
// for KCF, no resizing of a small box.
cv::Ptr<cv::Tracker> MakeOpenCvTracker(const RoverPeerConfig& c) {
  if (c.type == "csrt") {
    cv::TrackerCSRT::Params p;
    if (c.tuned) p.use_color_names = false, p.use_rgb = false, p.use_segmentation = false, p.use_gray = true;
    return cv::TrackerCSRT::create(p);
  }
  cv::TrackerKCF::Params p;
  if (c.tuned) p.desc_pca = 0, p.desc_npca = cv::TrackerKCF::GRAY, p.compress_feature = false, p.resize = false;
  return cv::TrackerKCF::create(p);
}

// CSRT and KCF take a box and BGR images (their default features expect colour); the
// designated pixel keeps its offset in the box.
std::expected<RoverPeerStep, std::string> OpenCvPeer(const RoverPeerConfig& config, const cv::Mat& first_grey8,
                                                     const core::Vec2& designated_px) {
  const int x0 = static_cast<int>(std::lround(designated_px.x())) - config.box_px / 2;
  const int y0 = static_cast<int>(std::lround(designated_px.y())) - config.box_px / 2;
  const cv::Rect box(x0, y0, config.box_px, config.box_px);
  if ((box & cv::Rect(0, 0, first_grey8.cols, first_grey8.rows)) != box)
    return std::unexpected(std::string("the peer's box leaves the first image"));
  auto tracker = MakeOpenCvTracker(config);
  cv::Mat bgr;
  cv::cvtColor(first_grey8, bgr, cv::COLOR_GRAY2BGR);
  try {
    tracker->init(bgr, box);
  } catch (const cv::Exception& e) {
    return std::unexpected(fmt::format("the peer's init() threw: {}", e.what()));
  }
  const core::Vec2 offset = designated_px - core::Vec2(x0 + 0.5 * (config.box_px - 1), y0 + 0.5 * (config.box_px - 1));
  return RoverPeerStep([tracker, offset](const cv::Mat& grey8) -> std::expected<core::Vec2, std::string> {
    cv::Mat image;
    cv::cvtColor(grey8, image, cv::COLOR_GRAY2BGR);
    cv::Rect b;
    try {
      if (!tracker->update(image, b)) return std::unexpected(std::string("the peer's update() reported a loss"));
    } catch (const cv::Exception& e) {
      return std::unexpected(fmt::format("the peer's update() threw: {}", e.what()));
    }
    return core::Vec2(b.x + 0.5 * (b.width - 1), b.y + 0.5 * (b.height - 1)) + offset;
  });
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, RoverPeerFactory> factories;
};
Registry& Peers() {
  static Registry r;
  return r;
}

std::expected<RoverPeerStep, std::string> MakePeer(const RoverPeerConfig& c, const cv::Mat& first_grey8,
                                                   const core::Vec2& px) {
  if (c.type == "csrt" || c.type == "kcf") return OpenCvPeer(c, first_grey8, px);
  RoverPeerFactory factory;
  {
    std::lock_guard lock(Peers().mutex);
    const auto it = Peers().factories.find(c.type);
    if (it != Peers().factories.end()) factory = it->second;
  }
  if (!factory) return std::unexpected(fmt::format("unknown peer type '{}'", c.type));
  return factory(c, first_grey8, px);
}

}  // namespace

void RegisterRoverPeerType(const std::string& type, RoverPeerFactory factory) {
  std::lock_guard lock(Peers().mutex);
  Peers().factories[type] = std::move(factory);
}

std::vector<std::string> RoverPeerTypes() {
  std::vector<std::string> out{"csrt", "kcf"};
  std::lock_guard lock(Peers().mutex);
  for (const auto& [type, factory] : Peers().factories) out.push_back(type);
  return out;
}

bool IsRoverPeerType(const std::string& type) {
  const auto types = RoverPeerTypes();
  return std::find(types.begin(), types.end(), type) != types.end();
}

std::expected<PeerTracker, std::string> PeerTracker::Create(const RoverPeerConfig& config, const cv::Mat& first_left,
                                                            const core::Vec2& designated_px) {
  auto step = MakePeer(config, ToGrey8(first_left), designated_px);
  if (!step) return std::unexpected(step.error());
  return PeerTracker(std::move(*step), designated_px);
}

tracker::target::VisualTargetUpdate PeerTracker::Update(const cv::Mat& left) {
  tracker::target::VisualTargetUpdate u;
  u.predicted_px = last_px_;
  const auto px = step_(ToGrey8(left));  // a peer's internal failure is its loss, not the run's
  if (px) last_px_ = *px;
  status_ = core::UpdateTrackerStatus(status_, px.has_value());
  u.target_found = px.has_value();
  u.status = status_;
  u.left_px = last_px_;
  u.loss = px ? "" : px.error();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  u.p_c = u.p_s = core::Vec3::Constant(nan);  // 2-D only
  return u;
}

}  // namespace homing::scenarios
