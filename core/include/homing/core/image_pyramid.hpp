#pragma once
// Gaussian image pyramids (OpenCV pyrDown) and the coordinate maps between levels.
// Level 0 is the full image; level l halves it l times. With pixel centres at integer
// coordinates, OpenCV's pyrDown keeps even samples, so x_l = x_0 / 2^l.
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"

namespace homing::core {

// levels >= 1 images: [0] is a shallow copy of image. Stops early when a level would
// be smaller than min_size_px on either side.
std::vector<cv::Mat> BuildPyramid(const cv::Mat& image, int levels, int min_size_px = 8);

inline Vec2 ToPyramidLevel(const Vec2& pixel_level0, int level) { return pixel_level0 / double(1 << level); }
inline Vec2 FromPyramidLevel(const Vec2& pixel_level, int level) { return pixel_level * double(1 << level); }

}  // namespace homing::core
