#include "homing/tracker/edge/illumination_monitor.hpp"

namespace homing::tracker::edge {

std::optional<LightLevel> IlluminationMonitor::Update(const cv::Mat& grey) {
  if (grey.empty()) return std::nullopt;
  flux_dn_ = cv::mean(grey)[0];
  if (average_dn_ < 0.0 || average_dn_ < params_.min_flux_dn) {
    average_dn_ = flux_dn_;
    return std::nullopt;
  }
  std::optional<LightLevel> event;
  if (level_ == LightLevel::kGood && flux_dn_ < params_.low_ratio * average_dn_) {
    event = LightLevel::kLow;
  } else if (level_ == LightLevel::kLow && flux_dn_ > params_.high_ratio * average_dn_) {
    event = LightLevel::kGood;
  }
  if (event) {
    level_ = *event;
    average_dn_ = flux_dn_;  // the new level's average starts from this frame
  } else {
    average_dn_ += params_.average_gain * (flux_dn_ - average_dn_);
  }
  return event;
}

}  // namespace homing::tracker::edge
