#pragma once
// Correlation tracking of a VO point (seed 003 section 2.1, step 2): the template's best
// normalized cross-correlation in a window about the predicted pixel, coarse to fine
// (the coarsest level exhaustive, each finer one +-2 px about the last peak), the peak
// refined to subpixel by the biquadratic fit of its 3x3 scores (core/subpixel_peak.hpp).
//
// The scores are cv::matchTemplate's TM_CCOEFF_NORMED (tested against it), computed for
// the small windows VO searches without its per-call cost: the cross term vectorised
// across the window's positions, the window sums and squares as running sums in double.
// One image pyramid serves every point of a frame.
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"

namespace homing::tracker::vo {

struct PatchMatch {
  core::Vec2 center_px = core::Vec2::Zero();  // the template centre, subpixel
  double score = -1.0;                        // NCC at the integer peak
};

// Zero-mean normalized cross-correlation of templ (CV_32F, any size) with image (CV_32F)
// for the template's top-left corner at every pixel of `corners` (inside the image with
// the template): a CV_32F corners.height x corners.width map, as cv::matchTemplate's
// TM_CCOEFF_NORMED would give on that crop; -1 where the image window is flat.
cv::Mat ZnccScores(const cv::Mat& image, const cv::Mat& templ, const cv::Rect& corners);

// The image and its halvings (level l: cv::pyrDown l times), shared by one frame's points.
std::vector<cv::Mat> BuildPatchPyramid(const cv::Mat& image, int levels);

// pyramid from BuildPatchPyramid (CV_32F), templ square with an odd side; search_px: the
// side of the window the template may lie in (its centre moves +-(search_px - side) / 2);
// at most `levels` of the pyramid are used (fewer where the template would fall under
// 5 px). Nothing where the window leaves the image.
std::optional<PatchMatch> MatchPatch(const std::vector<cv::Mat>& pyramid, const cv::Mat& templ,
                                     const core::Vec2& predicted_px, int search_px, int levels);

}  // namespace homing::tracker::vo
