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
    Enter(*event);
  } else {
    average_dn_ += params_.average_gain * (flux_dn_ - average_dn_);
  }
  return event;
}

std::optional<LightLevel> IlluminationMonitor::UpdateSites(int sites, int found, int model) {
  if (sites < params_.min_sites) return std::nullopt;
  const double fraction = static_cast<double>(found) / sites;
  if (model != model_ || found_average_ < 0.0) {  // another model's sites: another fraction
    model_ = model, found_average_ = fraction;
    return std::nullopt;
  }
  std::optional<LightLevel> event;
  if (level_ == LightLevel::kGood && fraction < found_average_ - params_.site_drop) {
    event = LightLevel::kLow;
  } else if (level_ == LightLevel::kLow && fraction > found_average_ + params_.site_rise) {
    event = LightLevel::kGood;
  }
  if (event) {
    Enter(*event);
    found_average_ = fraction;
  } else {
    found_average_ += params_.average_gain * (fraction - found_average_);
  }
  return event;
}

// Both cues' averages start again at the new level (the flux's from this frame's).
void IlluminationMonitor::Enter(LightLevel level) {
  level_ = level;
  if (average_dn_ >= 0.0) average_dn_ = flux_dn_;
  found_average_ = -1.0;
}

}  // namespace homing::tracker::edge
