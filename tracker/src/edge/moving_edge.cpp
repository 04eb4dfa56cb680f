#include "homing/tracker/edge/moving_edge.hpp"

#include <cmath>
#include <vector>

#include "homing/core/subpixel_peak.hpp"

namespace homing::tracker::edge {

float SampleBilinear(const cv::Mat& img, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) return std::nanf("");
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

std::optional<EdgeMatch> SearchMovingEdge(const cv::Mat& image, const core::Vec2& site, const core::Vec2& n,
                                          int range_px, double expected_contrast, const EdgeTrackerParams& p) {
  const core::Vec2 t(-n.y(), n.x());
  const int half = range_px + 2;
  // Profile along the normal, each sample the mean of three along the edge (an oriented
  // 3 x 3 mask: it follows the edge direction instead of the image axes).
  std::vector<float> profile(2 * half + 1);
  for (int k = -half; k <= half; ++k) {
    float sum = 0.0f;
    for (int j = -1; j <= 1; ++j) {
      const core::Vec2 q = site + k * n + j * t;
      const float v = SampleBilinear(image, q.x(), q.y());
      if (!std::isfinite(v)) return std::nullopt;
      sum += v;
    }
    profile[k + half] = sum / 3.0f;
  }
  auto derivative = [&](int k) { return 0.5 * (profile[k + half + 1] - profile[k + half - 1]); };
  int best = 0;
  double best_abs = 0.0;
  for (int k = -range_px; k <= range_px; ++k) {
    const double d = derivative(k), a = std::abs(d);
    if (a < p.min_contrast || a < std::abs(derivative(k - 1)) || a < std::abs(derivative(k + 1))) continue;
    if (expected_contrast != 0.0) {
      const double ratio = d / expected_contrast;  // negative when the sign differs
      if (ratio < p.contrast_ratio_min || ratio > p.contrast_ratio_max) continue;
    }
    if (a > best_abs) best_abs = a, best = k;
  }
  if (best_abs == 0.0) return std::nullopt;
  EdgeMatch m{static_cast<double>(best), derivative(best)};
  // Subpixel by the area (first-moment) rule on the profile 2 px either side: with levels
  // a and b at the window's ends, the edge sits at hi + 1/2 - sum (p_k - a) / (b - a).
  // This is exact for a step edge whose blur (pixel area, bilinear sampling, optics)
  // fits in the window, where a parabola through the derivative is biased by up to
  // a tenth of a pixel.
  const int lo = best - 2, hi = best + 2;  // within the profile, which has 2 px of margin
  const double a = profile[lo + half], b = profile[hi + half];
  if (std::abs(b - a) >= p.min_contrast) {
    double bright = 0.0;
    for (int k = lo; k <= hi; ++k) bright += (profile[k + half] - a) / (b - a);
    const double edge = hi + 0.5 - bright;
    if (std::abs(edge - best) <= 1.0) {
      m.offset_px = edge;
      return m;
    }
  }
  if (const auto off =
          core::ParabolaPeakOffset(std::abs(derivative(best - 1)), best_abs, std::abs(derivative(best + 1)))) {
    m.offset_px += *off;
  }
  return m;
}

}  // namespace homing::tracker::edge
