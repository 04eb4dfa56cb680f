#pragma once
// Illumination events from the image alone (issue 12; seed 004 IV.C.3's multi-model
// solution needs to know when the light drops): the image's mean grey level, the target's
// reflected flux, followed frame by frame. An abrupt fall below low_ratio of the good-light
// level is a change to low light; an abrupt rise above high_ratio of the low-light level is
// the light's return. The slow growth of the flux as the target approaches is followed by
// an exponential average and is never an event. Reads nothing but the image. On
// illumination.yaml the drops are to 0.50-0.51 of the flux and the returns 1.9-2.2 times
// it; a low sun that lights the faces toward the camera raises the flux instead (its 74 s
// change, x 1.47), which a flux test cannot call low light.
#include <optional>

#include <opencv2/core.hpp>

namespace homing::tracker::edge {

enum class LightLevel { kGood, kLow };

struct IlluminationMonitorParams {
  double low_ratio = 0.7;     // flux below this fraction of the good-light average: low light
  double high_ratio = 1.4;    // flux above this multiple of the low-light average: good light again
  double average_gain = 0.2;  // weight of the newest frame in each level's average
  double min_flux_dn = 0.2;   // below this mean grey level there is no target to measure
};

class IlluminationMonitor {
 public:
  explicit IlluminationMonitor(IlluminationMonitorParams params = {}) : params_(params) {}
  // The event of this frame (the level it changed to), if any. The first frame sets the
  // good-light reference: a run starts in good light.
  std::optional<LightLevel> Update(const cv::Mat& grey);
  LightLevel level() const { return level_; }
  double flux_dn() const { return flux_dn_; }

 private:
  IlluminationMonitorParams params_;
  LightLevel level_ = LightLevel::kGood;
  double average_dn_ = -1.0;  // of the current level; < 0 before the first frame
  double flux_dn_ = 0.0;
};

}  // namespace homing::tracker::edge
