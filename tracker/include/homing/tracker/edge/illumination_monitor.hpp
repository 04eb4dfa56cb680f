#pragma once
// Illumination events from the image alone (seed 004 IV.C.3's multi-model
// solution needs to know when the light drops): the image's mean grey level, the target's
// reflected flux, followed frame by frame. An abrupt fall below low_ratio of the good-light
// level is a change to low light; an abrupt rise above high_ratio of the low-light level is
// the light's return. The slow growth of the flux as the target approaches is followed by
// an exponential average and is never an event. Reads nothing but the image. On
// illumination.yaml the drops are to 0.50-0.51 of the flux and the returns 1.9-2.2 times
// it; a low sun that lights the faces toward the camera raises the flux instead (its 74 s
// change, x 1.47), which a flux test cannot call low light.
//
// The second cue is the tracker's site matches (UpdateSites, site-match statistics): the
// fraction of moving-edge sites that found their edge, followed by an exponential average
// per model; a sudden fall of site_drop below it is low light (the panels fade), a sudden
// rise of site_rise above it in low light the return. A light change moves it far more
// than the frames between changes do, and a low sun drops it while the flux rises
// (docs/results/rendezvous.md).
#include <optional>

#include <opencv2/core.hpp>

namespace homing::tracker::edge {

enum class LightLevel { kGood, kLow };

struct IlluminationMonitorParams {
  double low_ratio = 0.7;     // flux below this fraction of the good-light average: low light
  double high_ratio = 1.4;    // flux above this multiple of the low-light average: good light again
  double average_gain = 0.2;  // weight of the newest frame in each level's average
  double min_flux_dn = 0.2;   // below this mean grey level there is no target to measure
  double site_drop = 0.15;    // found fraction this far below its average: low light
  double site_rise = 0.12;    // this far above it, in low light: good light again
  int min_sites = 20;         // fewer sites sampled: no fraction to judge
};

class IlluminationMonitor {
 public:
  explicit IlluminationMonitor(IlluminationMonitorParams params = {}) : params_(params) {}
  // The event of this frame (the level it changed to), if any. The first frame sets the
  // good-light reference: a run starts in good light.
  std::optional<LightLevel> Update(const cv::Mat& grey);
  // The event from the frame's tracking (sites sampled and found with the model of index
  // `model`), if any; a change of model restarts the average.
  std::optional<LightLevel> UpdateSites(int sites, int found, int model);
  LightLevel level() const { return level_; }
  double flux_dn() const { return flux_dn_; }

 private:
  IlluminationMonitorParams params_;
  LightLevel level_ = LightLevel::kGood;
  double average_dn_ = -1.0;  // of the current level; < 0 before the first frame
  double flux_dn_ = 0.0;
  double found_average_ = -1.0;  // < 0: none yet (or the model just changed)
  int model_ = -1;

  void Enter(LightLevel level);
};

}  // namespace homing::tracker::edge
