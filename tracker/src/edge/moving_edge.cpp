#include "homing/tracker/edge/moving_edge.hpp"

#include <algorithm>
#include <cmath>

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

namespace {

// The edge of a derivative peak at profile index `best` (value d), to subpixel: by the
// area (first-moment) rule on the profile 2 px either side: with levels a and b at the
// window's ends, the edge sits at hi + 1/2 - sum (p_k - a) / (b - a). This is exact for a
// step edge whose blur (pixel area, bilinear sampling, optics) fits in the window, where a
// parabola through the derivative is biased by up to a tenth of a pixel; the parabola is
// the fallback. The profile has 2 px of margin beyond the search range.
EdgeMatch LocateEdge(const float* profile, int best, double d, const EdgeTrackerParams& p) {
  auto derivative = [&](int k) { return 0.5 * (profile[k + 1] - profile[k - 1]); };
  EdgeMatch m{static_cast<double>(best), d};
  const int lo = best - 2, hi = best + 2;
  const double a = profile[lo], b = profile[hi];
  if (std::abs(b - a) >= p.min_contrast) {
    double bright = 0.0;
    for (int k = lo; k <= hi; ++k) bright += (profile[k] - a) / (b - a);
    const double edge = hi + 0.5 - bright;
    if (std::abs(edge - best) <= 1.0) {
      m.offset_px = edge;
      return m;
    }
  }
  if (const auto off =
          core::ParabolaPeakOffset(std::abs(derivative(best - 1)), std::abs(d), std::abs(derivative(best + 1)))) {
    m.offset_px += *off;
  }
  return m;
}

}  // namespace

EdgeProfileSearch SearchEdgeProfile(const cv::Mat& image, const core::Vec2& site, const core::Vec2& n, int range_px,
                                    double expected_contrast, const EdgeTrackerParams& p, int max_hypotheses) {
  EdgeProfileSearch result;
  std::vector<EdgeMatch>& out = result.matches;
  const core::Vec2 t(-n.y(), n.x());
  const int half = range_px + 2;
  // Profile along the normal, each sample the mean of 2 m + 1 along the edge (an oriented
  // mask: it follows the edge direction instead of the image axes, and averages the
  // sensor noise over the edge's length).
  const int mask = p.mask_half_length_px;
  float profile_buffer[2 * 104 + 1];  // range_px <= 100 (EdgeTrackerParams::Validate)
  float* profile = profile_buffer + half;
  for (int k = -half; k <= half; ++k) {
    float sum = 0.0f;
    for (int j = -mask; j <= mask; ++j) {
      const core::Vec2 q = site + k * n + j * t;
      const float v = SampleBilinear(image, q.x(), q.y());
      if (!std::isfinite(v)) return result;
      sum += v;
    }
    profile[k] = sum / static_cast<float>(2 * mask + 1);
  }
  result.in_image = true;
  const auto [lo, hi] = std::minmax_element(profile - half, profile + half + 1);
  result.profile_range = *hi - *lo;
  auto derivative = [&](int k) { return 0.5 * (profile[k + 1] - profile[k - 1]); };
  struct Peak {
    int k;
    double d;
  };
  // Peaks of the central difference above the threshold; where there is none, peaks whose
  // step (half the change over +-2 px, of the peak's sign) is: the two agree on a sharp
  // step, but a blurred one spreads its change wider than a central difference spans (a
  // 0.9 px Gaussian keeps 0.37 C of a step C in the difference, 0.49 C in the step), and
  // what Observable promised is then found. Only as the fallback: in clutter the step
  // test also passes ramps, and a sharp edge in range is the better match.
  std::vector<Peak> peaks;
  for (const bool by_step : {false, true}) {
    for (int k = -range_px; k <= range_px; ++k) {
      const double d = derivative(k), a = std::abs(d);
      if (a < std::abs(derivative(k - 1)) || a < std::abs(derivative(k + 1))) continue;
      const double step = 0.5 * (profile[k + 2] - profile[k - 2]);
      if (by_step ? !(step * d > 0.0 && std::abs(step) >= p.min_contrast) : a < p.min_contrast) continue;
      if (expected_contrast != 0.0) {
        const double ratio = d / expected_contrast;  // negative when the sign differs
        if (ratio < p.contrast_ratio_min || ratio > p.contrast_ratio_max) continue;
      }
      if (!peaks.empty() && peaks.back().k == k - 1 && std::abs(peaks.back().d) == a) continue;  // a plateau: once
      peaks.push_back({k, d});
    }
    if (!peaks.empty()) break;
  }
  std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return std::abs(a.d) > std::abs(b.d); });
  if (static_cast<int>(peaks.size()) > max_hypotheses) peaks.resize(std::max(0, max_hypotheses));
  for (const Peak& peak : peaks) out.push_back(LocateEdge(profile, peak.k, peak.d, p));
  return result;
}

std::vector<EdgeMatch> SearchMovingEdges(const cv::Mat& image, const core::Vec2& site, const core::Vec2& n,
                                         int range_px, double expected_contrast, const EdgeTrackerParams& p,
                                         int max_hypotheses) {
  return SearchEdgeProfile(image, site, n, range_px, expected_contrast, p, max_hypotheses).matches;
}

std::optional<EdgeMatch> SearchMovingEdge(const cv::Mat& image, const core::Vec2& site, const core::Vec2& n,
                                          int range_px, double expected_contrast, const EdgeTrackerParams& p) {
  const auto all = SearchMovingEdges(image, site, n, range_px, expected_contrast, p, 1);
  if (all.empty()) return std::nullopt;
  return all.front();
}

}  // namespace homing::tracker::edge
