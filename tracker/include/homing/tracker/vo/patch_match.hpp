#pragma once
// Correlation tracking of a VO point (seed 003 section 2.1, step 2): the template's best
// normalized cross-correlation in a window about the predicted pixel, coarse to fine
// (OpenCV's cv::matchTemplate, TM_CCOEFF_NORMED, on pyramids of the window's crop: the
// coarsest level exhaustive, each finer one +-2 px about the last peak), the peak refined
// to subpixel by the biquadratic fit of its 3x3 scores (core/subpixel_peak.hpp).
#include <optional>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"

namespace homing::tracker::vo {

struct PatchMatch {
  core::Vec2 center_px = core::Vec2::Zero();  // the template centre, subpixel
  double score = -1.0;                        // NCC at the integer peak
};

// image and templ CV_32F, templ square with an odd side; search_px: the side of the
// window the template may lie in (its centre moves +-(search_px - side) / 2). Nothing
// where the window leaves the image.
std::optional<PatchMatch> MatchPatch(const cv::Mat& image, const cv::Mat& templ, const core::Vec2& predicted_px,
                                     int search_px, int levels);

}  // namespace homing::tracker::vo
