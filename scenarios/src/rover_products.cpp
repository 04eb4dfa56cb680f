#include "rover_products.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace homing::scenarios {

cv::Mat WithCrosses(const cv::Mat& grey32, const std::vector<std::pair<core::Vec2, cv::Scalar>>& crosses) {
  cv::Mat grey, colour;
  grey32.convertTo(grey, CV_8U, 255.0);
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  for (const auto& [px, colour_bgr] : crosses) {
    cv::drawMarker(colour, cv::Point(int(std::lround(px.x())), int(std::lround(px.y()))), colour_bgr, cv::MARKER_CROSS,
                   9, 1);
  }
  return colour;
}

cv::Mat Subframe(const cv::Mat& image, const core::Vec2& px) {
  cv::Mat sub;
  cv::getRectSubPix(image, cv::Size(161, 161), cv::Point2f(float(px.x()), float(px.y())), sub);
  return sub;
}

cv::Mat SubframeStrip(const std::vector<cv::Mat>& subframes, int template_px, int max_subframes) {
  if (subframes.empty()) return {};
  constexpr int kSide = 161;
  const int n = std::min<int>(max_subframes, static_cast<int>(subframes.size()));
  cv::Mat strip(kSide, n * (kSide + 4), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < n; ++i) {
    const std::size_t u = i * (subframes.size() - 1) / std::max(1, n - 1);
    cv::Mat grey, colour;
    subframes[u].convertTo(grey, CV_8U, 255.0);
    cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
    const int h = template_px / 2;
    cv::rectangle(colour, cv::Rect(kSide / 2 - h, kSide / 2 - h, template_px, template_px), cv::Scalar(0, 255, 0));
    colour.copyTo(strip(cv::Rect(i * (kSide + 4), 0, kSide, kSide)));
  }
  return strip;
}

}  // namespace homing::scenarios
