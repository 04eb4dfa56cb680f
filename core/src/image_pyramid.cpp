#include "homing/core/image_pyramid.hpp"

#include <opencv2/imgproc.hpp>

namespace homing::core {

std::vector<cv::Mat> BuildPyramid(const cv::Mat& image, int levels, int min_size_px) {
  std::vector<cv::Mat> out;
  if (image.empty() || levels < 1) return out;
  out.push_back(image);
  for (int l = 1; l < levels; ++l) {
    const cv::Mat& prev = out.back();
    if ((prev.cols + 1) / 2 < min_size_px || (prev.rows + 1) / 2 < min_size_px) break;
    cv::Mat next;
    cv::pyrDown(prev, next);
    out.push_back(next);
  }
  return out;
}

}  // namespace homing::core
