#pragma once
// The rover runs' engineering data products (seed 000 section 5.6; private to
// scenarios/): an image with crosses at tracked or designated points, and seed 001
// Fig. 15/17's strip of the 161x161 subframes around the tracked point.
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/types.hpp"
#include "homing/tracker/target/visual_target_tracker.hpp"

namespace homing::scenarios {

// A grey CV_32F image in [0, 1] as BGR8 with a cross (colour BGR) at each pixel.
cv::Mat WithCrosses(const cv::Mat& grey32, const std::vector<std::pair<core::Vec2, cv::Scalar>>& crosses);
// The 161x161 subframe (grey CV_32F) around px.
cv::Mat Subframe(const cv::Mat& image, const core::Vec2& px);
// Up to max_subframes of the subframes, evenly spaced in time, side by side, the
// template_px window drawn at each centre; empty when there are none.
cv::Mat SubframeStrip(const std::vector<cv::Mat>& subframes, int template_px = 21, int max_subframes = 12);

// The per-step log's columns of one tracker update (seed 000 5.6: 2-D, 3-D, uncertainty,
// scores, scale, roll, the loss): the header's names and one row's values, no line end.
std::string UpdateCsvHeader();
std::string UpdateCsvColumns(const tracker::target::VisualTargetUpdate& u);

}  // namespace homing::scenarios
