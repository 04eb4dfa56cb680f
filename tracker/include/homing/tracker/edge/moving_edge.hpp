#pragma once
// The moving-edge search of seed 004 Fig. 3: from a site on a projected model edge, search
// +-R px along the edge normal for the image edge of maximum likelihood: the strongest
// gradient along the normal whose sign and magnitude agree with the site's previous
// match, located to subpixel precision.
#include <optional>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"
#include "homing/tracker/edge/edge_params.hpp"

namespace homing::tracker::edge {

struct EdgeMatch {
  double offset_px = 0.0;  // along the normal from the site
  double contrast = 0.0;   // signed gradient along the normal at the match
};

// image: CV_32F grey levels. expected_contrast: the site's last contrast, or 0 for the
// first search (then only the threshold applies).
std::optional<EdgeMatch> SearchMovingEdge(const cv::Mat& image, const core::Vec2& site, const core::Vec2& unit_normal,
                                          int range_px, double expected_contrast, const EdgeTrackerParams& params);

// Bilinear grey level at a subpixel location (x column, y row); NaN outside.
float SampleBilinear(const cv::Mat& image, double x, double y);

}  // namespace homing::tracker::edge
