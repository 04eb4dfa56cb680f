#pragma once
// Point stereo (seed 001 section 4.4): the right-image match of one left-image point,
// searched only along its epipolar curve (the left pixel's ray projected through the
// right model, so a lens's distortion bends it) within +-vertical_tolerance_px across it:
// with a predicted range (tracking), over max_disparity_px of disparity centred on its
// disparity (seed 001: half the NCC search width); without one, over max_disparity_px from
// max_range_m toward min_range_m (a designation sets it to the whole curve between them:
// the disparities the rig's baseline and focal length give those ranges); NCC of the left
// template
// (score: the seed's stereo match score, loss criterion 2 below 0.7), refined to
// subpixel along the curve.
#include <expected>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "homing/core/placed_camera.hpp"

namespace homing::tracker::target {

struct PointStereoMatchParams {
  int template_px = 21;
  int vertical_tolerance_px = 2;   // seed 001: 2 px
  double max_disparity_px = 80.0;  // about a predicted range: half the 161 px search window
  double min_range_m = 0.3;        // nearest point searched along the ray
  double max_range_m = 0.0;        // where the search without a prediction starts (0: infinity)
  int refine_candidates = 3;       // the coarse pass's best samples searched about in full
  // The coarse pass at every sample of the curve itself, the tolerance's rows searched in
  // the refinement alone (a calibrated pair: the match lies within a pixel of the curve);
  // otherwise at every other sample, at the tolerance's ends and middle.
  bool coarse_on_curve = false;
};

struct PointStereoMatch {
  core::Vec2 right_px = core::Vec2::Zero();
  double score = -1.0;
  double disparity_px = 0.0;  // distance along the curve from the point at infinity
};

// Any two models placed in one frame (a rover's navcams, visual odometry's pairs).
std::expected<PointStereoMatch, std::string> MatchPointStereo(const cv::Mat& left, const cv::Mat& right,
                                                              const core::PlacedCamera& left_cam,
                                                              const core::PlacedCamera& right_cam,
                                                              const core::Vec2& left_px,
                                                              const PointStereoMatchParams& params = {},
                                                              std::optional<double> predicted_range_m = std::nullopt);

}  // namespace homing::tracker::target
