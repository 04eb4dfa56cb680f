#pragma once
// Interest points for visual odometry (seed 003 section 2.1, step 1): the Shi-Tomasi
// interest (the smaller eigenvalue of the gradient structure tensor) on the half-
// resolution image, the best few per image block so that the points spread evenly over
// the scene (a rock's texture would otherwise take them all), above a fraction of the
// strongest interest of the blocks searched (only the blocks still short of points).
#include <expected>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/input_error.hpp"
#include "homing/core/types.hpp"

namespace homing::tracker::vo {

struct FeatureParams {
  int grid_cols = 8, grid_rows = 6;  // image blocks
  int per_block = 4;                 // points kept per block at most
  double quality = 0.01;             // of the strongest interest searched
  double min_separation_px = 12.0;   // between points of a block (full resolution)
  int border_px = 16;                // no point closer to the image border

  std::expected<void, core::InputError> Validate() const;
};

// Points of `image` (CV_32F), full-resolution pixels. A block that already holds
// per_block of `occupied` (points kept from the last pair) gets no new one, and a new
// point keeps min_separation_px from them.
std::vector<core::Vec2> DetectFeatures(const cv::Mat& image, const FeatureParams& params,
                                       const std::vector<core::Vec2>& occupied = {});

}  // namespace homing::tracker::vo
