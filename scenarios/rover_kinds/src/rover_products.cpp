#include "homing/scenarios/rover_products.hpp"

#include <fmt/format.h>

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

std::string UpdateCsvHeader() {
  return "left_px_x,left_px_y,right_px_x,right_px_y,predicted_px_x,predicted_px_y,p_c_x,p_c_y,p_c_z,sigma_c_x,"
         "sigma_c_y,sigma_c_z,ncc_score,stereo_score,scale,roll_deg,affine_stages,loss";
}

std::string UpdateCsvColumns(const tracker::target::VisualTargetUpdate& u) {
  auto sigma = [&](int i) { return std::sqrt(std::max(0.0, u.covariance_c(i, i))); };
  return fmt::format(
      "{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.4f},{:.4f},{:.4f},{:.5f},{:.5f},{:.5f},{:.4f},{:.4f},{:.4f},{:.3f},"
      "{},\"{}\"",
      u.left_px.x(), u.left_px.y(), u.right_px.x(), u.right_px.y(), u.predicted_px.x(), u.predicted_px.y(), u.p_c.x(),
      u.p_c.y(), u.p_c.z(), sigma(0), sigma(1), sigma(2), u.ncc_score, u.stereo_score, u.scale, u.roll_rad / core::kDeg,
      u.affine_stages, u.loss);
}

}  // namespace homing::scenarios
