#include "homing/tracker/edge/truncated_distance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace homing::tracker::edge {
namespace {

// Each pixel's distance to the nearest 0 in its column, capped at cap.
void ColumnDistance(const cv::Mat& free, std::uint16_t cap, cv::Mat& g) {
  g.create(free.size(), CV_16U);
  for (int y = 0; y < free.rows; ++y) {
    const std::uint8_t* f = free.ptr<std::uint8_t>(y);
    const std::uint16_t* up = y > 0 ? g.ptr<std::uint16_t>(y - 1) : nullptr;
    std::uint16_t* r = g.ptr<std::uint16_t>(y);
    for (int x = 0; x < free.cols; ++x) r[x] = f[x] == 0 ? 0 : up ? std::min<std::uint16_t>(up[x] + 1, cap) : cap;
  }
  for (int y = free.rows - 2; y >= 0; --y) {
    const std::uint16_t* down = g.ptr<std::uint16_t>(y + 1);
    std::uint16_t* r = g.ptr<std::uint16_t>(y);
    for (int x = 0; x < free.cols; ++x) r[x] = std::min<std::uint16_t>(r[x], down[x] + 1);
  }
}

}  // namespace

void TruncatedDistance(const cv::Mat& free, int radius_px, cv::Mat& out, cv::Mat& column) {
  CV_Assert(free.type() == CV_8U);
  if (radius_px < 1 || radius_px > 127) {  // squared distances past 16 bits
    cv::distanceTransform(free, out, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    return;
  }
  const int R = radius_px, W = free.cols;
  const auto cap = static_cast<std::uint16_t>(R + 1);  // past the radius: one more
  ColumnDistance(free, cap, column);
  const cv::Mat& g = column;
  std::vector<float> root(2 * cap * cap + 1);  // sqrt of each squared distance, as OpenCV's float
  for (std::size_t i = 0; i < root.size(); ++i) root[i] = std::sqrt(static_cast<float>(i));
  out.create(free.size(), CV_32F);
  const auto far = static_cast<std::uint16_t>(cap * cap);
  std::vector<std::uint16_t> sq(W + 2 * R, far), best(W);  // sq: the row's squared column distances, padded
  for (int y = 0; y < free.rows; ++y) {
    const std::uint16_t* column = g.ptr<std::uint16_t>(y);
    for (int x = 0; x < W; ++x) best[x] = sq[R + x] = static_cast<std::uint16_t>(column[x] * column[x]);
    for (int dx = 1; dx <= R; ++dx) {  // vectorised over x
      const auto d2 = static_cast<std::uint16_t>(dx * dx);
      const std::uint16_t *left = sq.data() + R - dx, *right = sq.data() + R + dx;
      for (int x = 0; x < W; ++x)
        best[x] = std::min<std::uint16_t>(best[x], static_cast<std::uint16_t>(d2 + std::min(left[x], right[x])));
    }
    float* o = out.ptr<float>(y);
    for (int x = 0; x < W; ++x) o[x] = root[best[x]];
  }
}

}  // namespace homing::tracker::edge
