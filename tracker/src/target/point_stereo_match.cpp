#include "homing/tracker/target/point_stereo_match.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "homing/core/subpixel_peak.hpp"
#include "homing/tracker/target/ncc.hpp"

namespace homing::tracker::target {
namespace {

// The left template, mean removed, and its norm: eq. 11's fixed half.
struct ZeroMeanTemplate {
  std::vector<float> values;
  double norm = 0.0;
};
ZeroMeanTemplate Prepare(const cv::Mat& patch) {
  ZeroMeanTemplate t;
  t.values.assign(patch.begin<float>(), patch.end<float>());
  double mean = 0.0;
  for (float v : t.values) mean += v;
  mean /= t.values.size();
  for (float& v : t.values) v = float(v - mean), t.norm += double(v) * v;
  t.norm = std::sqrt(t.norm);
  return t;
}

// eq. 11 of the template against the right image's n x n window centred at c, sampled
// bilinearly (all pixels share the same fractional weights), without allocating.
double NccBilinear(const cv::Mat& image, const ZeroMeanTemplate& t, const core::Vec2& c, int n) {
  const double x0 = c.x() - 0.5 * (n - 1), y0 = c.y() - 0.5 * (n - 1);
  const int ix = static_cast<int>(std::floor(x0)), iy = static_cast<int>(std::floor(y0));
  const float fx = float(x0 - ix), fy = float(y0 - iy);
  const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  float s = 0, s2 = 0, cross = 0;  // 441 terms of O(1): float keeps ~6 digits and vectorises
  for (int r = 0; r < n; ++r) {
    const float* a = image.ptr<float>(iy + r) + ix;
    const float* b = image.ptr<float>(iy + r + 1) + ix;
    const float* T = t.values.data() + r * n;
#pragma omp simd reduction(+ : s, s2, cross)  // the sums may be reassociated: they vectorise
    for (int k = 0; k < n; ++k) {
      const float v = w00 * a[k] + w01 * a[k + 1] + w10 * b[k] + w11 * b[k + 1];
      s += v, s2 += v * v, cross += v * T[k];
    }
  }
  const double var = double(s2) - double(s) * s / (n * n);
  if (!(var > 1e-9) || !(t.norm > 1e-9)) return -1.0;
  return cross / (std::sqrt(var) * t.norm);
}

bool PatchInside(const cv::Mat& image, const core::Vec2& c, int n) {
  const double h = 0.5 * (n - 1) + 1.0;
  return c.x() - h >= 0 && c.y() - h >= 0 && c.x() + h <= image.cols - 1 && c.y() + h <= image.rows - 1;
}

cv::Mat Patch(const cv::Mat& image, const core::Vec2& c, int n) {
  cv::Mat p;
  cv::getRectSubPix(image, cv::Size(n, n), cv::Point2f(float(c.x()), float(c.y())), p, CV_32F);
  return p;
}

}  // namespace

namespace {

constexpr int kMaxCurveSamples = 20000;  // a 20000 px disparity range: no rig has one

// The samples of the epipolar curve to search: inverse ranges [lo, hi] at about one pixel
// a step: a span of max_disparity_px centred on the predicted range where there is one,
// else from 1 / max_range_m, both within 1 / min_range_m.
struct CurveSpan {
  double inverse_lo, inverse_hi;
  int steps;
};
std::expected<CurveSpan, std::string> SearchSpan(double px_per_inverse_m, const PointStereoMatchParams& params,
                                                 std::optional<double> predicted_range_m) {
  const double span_inverse = params.max_disparity_px / px_per_inverse_m;
  double inverse_lo = params.max_range_m > params.min_range_m ? 1.0 / params.max_range_m : 0.0;
  if (predicted_range_m && *predicted_range_m > params.min_range_m) {
    inverse_lo = std::max(0.0, 1.0 / *predicted_range_m - 0.5 * span_inverse);
  }
  const double inverse_hi = std::min(1.0 / params.min_range_m, inverse_lo + span_inverse);
  const double span_px = std::ceil((inverse_hi - inverse_lo) * px_per_inverse_m);
  if (!(span_px <= kMaxCurveSamples))
    return std::unexpected(fmt::format("the search spans {:.0f} px of disparity (at most {}): raise min_range_m",
                                       span_px, kMaxCurveSamples));
  return CurveSpan{inverse_lo, inverse_hi, std::max(2, static_cast<int>(span_px))};
}

// The best sample along the curve, refined between its neighbours by a parabola.
std::expected<PointStereoMatch, std::string> BestOnCurve(const std::vector<double>& best_along,
                                                         const std::vector<core::Vec2>& where,
                                                         const core::Vec2& at_infinity) {
  const int steps = static_cast<int>(best_along.size()) - 1;
  const auto best = std::max_element(best_along.begin(), best_along.end());
  if (*best < -1.0) return std::unexpected(std::string("the epipolar search leaves the right image"));
  const int k = static_cast<int>(best - best_along.begin());
  PointStereoMatch m{where[k], *best, (where[k] - at_infinity).norm()};
  if (k > 0 && k < steps && best_along[k - 1] > -1.0 && best_along[k + 1] > -1.0) {
    if (auto off = core::ParabolaPeakOffset(best_along[k - 1], best_along[k], best_along[k + 1]); off) {
      const core::Vec2 next = *off > 0 ? where[k + 1] : where[k - 1];
      m.right_px = where[k] + std::abs(*off) * (next - where[k]);
      m.disparity_px = (m.right_px - at_infinity).norm();
    }
  }
  return m;
}

}  // namespace

std::expected<PointStereoMatch, std::string> MatchPointStereo(
    const cv::Mat& left, const cv::Mat& right, const core::PlacedCamera& left_cam, const core::PlacedCamera& right_cam,
    const core::Vec2& left_px, const PointStereoMatchParams& params, std::optional<double> predicted_range_m) {
  const int n = params.template_px;
  if (!PatchInside(left, left_px, n)) return std::unexpected(std::string("the left template leaves the image"));
  const auto ray = left_cam.Unproject(left_px);
  if (!ray) return std::unexpected(std::string("the left pixel has no ray"));
  const core::Vec3 dir = ray->direction.normalized();
  auto curve = [&](double inverse_range) -> std::optional<core::Vec2> {
    const auto p = right_cam.Project(ray->origin + (inverse_range > 0 ? 1.0 / inverse_range : 1e7) * dir);
    return p ? std::optional<core::Vec2>(p->pixel) : std::nullopt;
  };
  const auto at_infinity = curve(0.0), nearest = curve(1.0 / params.min_range_m);
  if (!at_infinity || !nearest) return std::unexpected(std::string("the epipolar curve leaves the right model"));
  // Disparity grows about linearly with inverse range: sample the curve at ~1 px steps.
  const double px_per_inverse_m = (*nearest - *at_infinity).norm() * params.min_range_m;
  if (!(px_per_inverse_m > 1e-9)) return std::unexpected(std::string("the cameras have no baseline"));
  const auto span = SearchSpan(px_per_inverse_m, params, predicted_range_m);
  if (!span) return std::unexpected(span.error());
  const auto [inverse_lo, inverse_hi, steps] = *span;
  const ZeroMeanTemplate templ = Prepare(Patch(left, left_px, n));
  const int tol = params.vertical_tolerance_px, rows = 2 * tol + 1;
  std::vector<double> best_along(steps + 1, -2.0), score((steps + 1) * rows, -2.0);
  std::vector<core::Vec2> where(steps + 1, core::Vec2::Zero()), on_curve(steps + 1, core::Vec2::Zero());
  std::vector<bool> valid(steps + 1, false);
  for (int k = 0; k <= steps; ++k) {
    const auto c = curve(inverse_lo + (inverse_hi - inverse_lo) * k / steps);
    if (c) on_curve[k] = *c, valid[k] = true;
  }
  auto evaluate = [&](int k, int dv) {
    if (k < 0 || k > steps || !valid[k]) return;
    double& s = score[k * rows + dv + tol];
    if (s > -2.0) return;  // evaluated already
    const core::Vec2 q = on_curve[k] + core::Vec2(0.0, dv);
    if (!PatchInside(right, q, n)) return;
    s = NccBilinear(right, templ, q, n);
    if (s > best_along[k]) best_along[k] = s, where[k] = q;
  };
  // Coarse: every other sample at the tolerance's ends and middle (the texture stays
  // correlated over a pixel or two), or every sample on the curve itself (a third fewer
  // scores; every other one there missed peaks of a 19 px template on fine regolith);
  // then every offset around the refine_candidates best.
  const int coarse_tol = params.coarse_on_curve ? 0 : tol;
  for (int k = 0; k <= steps; k += params.coarse_on_curve ? 1 : 2) {
    for (int dv = -coarse_tol; dv <= coarse_tol; dv += std::max(1, coarse_tol)) evaluate(k, dv);
  }
  std::vector<int> order(steps + 1);
  for (int k = 0; k <= steps; ++k) order[k] = k;
  const int refined = std::min(std::max(1, params.refine_candidates), steps + 1);
  std::partial_sort(order.begin(), order.begin() + refined, order.end(),
                    [&](int a, int b) { return best_along[a] > best_along[b]; });
  for (int i = 0; i < refined; ++i) {
    const int centre = order[i];
    if (best_along[centre] < -1.0) break;
    for (int k = centre - 2; k <= centre + 2; ++k)
      for (int dv = -tol; dv <= tol; ++dv) evaluate(k, dv);
  }
  return BestOnCurve(best_along, where, *at_infinity);
}

}  // namespace homing::tracker::target
