#include "homing/bench/visp_peers.hpp"

#include <memory>

#include "homing/scenarios/rover.hpp"
#include "homing/visp/template_tracker.hpp"

namespace homing::bench {
namespace {

visp::GreyView View(const cv::Mat& grey8) {
  return {grey8.ptr<std::uint8_t>(0), grey8.cols, grey8.rows, static_cast<int>(grey8.step[0])};
}

std::expected<scenarios::RoverPeerStep, std::string> VispZncc(const scenarios::RoverPeerConfig& c,
                                                              const cv::Mat& first_grey8, const core::Vec2& px) {
  visp::TemplateTrackerSettings s;
  s.box_px = c.box_px;
  s.affine = true;
  if (c.tuned) s.pyramid_levels = 2, s.iteration_max = 100;
  std::string error;
  std::shared_ptr<visp::ZnccTemplateTracker> tracker =
      visp::ZnccTemplateTracker::Create(View(first_grey8), px, s, error);
  if (!tracker) return std::unexpected("visp_zncc: " + error);
  return scenarios::RoverPeerStep([tracker](const cv::Mat& grey8) -> std::expected<core::Vec2, std::string> {
    const auto centre = tracker->Track(View(grey8));
    if (!centre) return std::unexpected("visp_zncc: " + tracker->error());
    return *centre;
  });
}

}  // namespace

void RegisterVispRoverPeers() { scenarios::RegisterRoverPeerType("visp_zncc", VispZncc); }

}  // namespace homing::bench
