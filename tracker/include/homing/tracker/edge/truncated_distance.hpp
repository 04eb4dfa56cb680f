#pragma once
// The Euclidean distance transform where only distances up to a radius matter (the chamfer's
// truncated scores): exact there, equal to OpenCV's DIST_L2 / DIST_MASK_PRECISE, and several
// times cheaper, since no parabola envelope is needed when every candidate lies within the
// radius: a column pass gives each pixel its vertical distance (capped past the radius), a
// row pass the least dx^2 + dy^2 over |dx| <= radius.
#include <opencv2/core.hpp>

namespace homing::tracker::edge {

// free: CV_8U, 0 where a feature lies. out: CV_32F, the distance to the nearest 0 where it
// is at most radius_px, a value above radius_px elsewhere. radius_px in [1, 127] (larger:
// OpenCV's exact transform). out and column (scratch) keep their memory where the size
// fits: a frame loop's buffers.
void TruncatedDistance(const cv::Mat& free, int radius_px, cv::Mat& out, cv::Mat& column);

}  // namespace homing::tracker::edge
