#include "homing/tracker/vo/patch_match.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "homing/core/subpixel_peak.hpp"

namespace homing::tracker::vo {
namespace {

constexpr int kLanes = 8;  // two SSE registers of four
using Quad = float __attribute__((vector_size(4 * sizeof(float))));

// Sums of the image and of its square over every n x m window whose top-left corner is
// in `corners`: running sums along rows, then along columns (double: the variance is a
// small difference of large sums).
void WindowSums(const cv::Mat& image, const cv::Rect& corners, int n_rows, int n_cols, std::vector<double>& sum,
                std::vector<double>& sum_sq) {
  const int w = corners.width, h = corners.height, rows = h + n_rows - 1;
  std::vector<double> row_sum(static_cast<std::size_t>(rows) * w), row_sq(row_sum.size());
  for (int r = 0; r < rows; ++r) {
    const float* I = image.ptr<float>(corners.y + r) + corners.x;
    double s = 0.0, s2 = 0.0;
    for (int k = 0; k < n_cols; ++k) s += I[k], s2 += double(I[k]) * I[k];
    for (int x = 0; x < w; ++x) {
      row_sum[r * w + x] = s, row_sq[r * w + x] = s2;
      if (x + 1 == w) break;
      const double out = I[x], in = I[x + n_cols];
      s += in - out, s2 += in * in - out * out;
    }
  }
  sum.assign(static_cast<std::size_t>(h) * w, 0.0), sum_sq.assign(sum.size(), 0.0);
  for (int x = 0; x < w; ++x) {
    double s = 0.0, s2 = 0.0;
    for (int r = 0; r < n_rows; ++r) s += row_sum[r * w + x], s2 += row_sq[r * w + x];
    for (int y = 0; y < h; ++y) {
      sum[y * w + x] = s, sum_sq[y * w + x] = s2;
      if (y + 1 == h) break;
      s += row_sum[(y + n_rows) * w + x] - row_sum[y * w + x];
      s2 += row_sq[(y + n_rows) * w + x] - row_sq[y * w + x];
    }
  }
}

// The template's top-left corner at the best score in [x0, x1] x [y0, y1] of `image`
// (clamped to where it fits), with the scores of that area and their origin.
std::optional<std::pair<cv::Point, double>> BestIn(const cv::Mat& image, const cv::Mat& templ, int x0, int y0, int x1,
                                                   int y1, cv::Mat& scores, cv::Point& scores_origin) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, image.cols - templ.cols), y1 = std::min(y1, image.rows - templ.rows);
  if (x1 < x0 || y1 < y0) return std::nullopt;
  scores = ZnccScores(image, templ, cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1));
  scores_origin = cv::Point(x0, y0);
  float best = -2.0f;
  cv::Point at;
  for (int y = 0; y < scores.rows; ++y) {
    const float* v = scores.ptr<float>(y);
    for (int x = 0; x < scores.cols; ++x)
      if (v[x] > best) best = v[x], at = cv::Point(x, y);
  }
  if (!(best > -1.0f)) return std::nullopt;
  return std::pair{at + scores_origin, best};
}

}  // namespace

cv::Mat ZnccScores(const cv::Mat& image, const cv::Mat& templ, const cv::Rect& corners) {
  const int n_rows = templ.rows, n_cols = templ.cols, w = corners.width, h = corners.height;
  const double count = double(n_rows) * n_cols;
  // The template's mean taken out (the cross term then needs no image mean) and, for
  // float accuracy, the image shifted by the template's mean (the cross term is blind to
  // it; the window sums are taken before the shift). Plain buffers: at VO's window sizes
  // the per-call cost of library calls would outweigh the sums.
  double t_sum = 0.0;
  for (int r = 0; r < n_rows; ++r)
    for (int k = 0; k < n_cols; ++k) t_sum += templ.at<float>(r, k);
  const float t_mean = float(t_sum / count);
  std::vector<float> t0(static_cast<std::size_t>(n_rows) * n_cols);
  double t_norm2 = 0.0;
  for (int r = 0; r < n_rows; ++r)
    for (int k = 0; k < n_cols; ++k) {
      const float v = templ.at<float>(r, k) - t_mean;
      t0[r * n_cols + k] = v, t_norm2 += double(v) * v;
    }
  std::vector<double> sum, sum_sq;
  WindowSums(image, corners, n_rows, n_cols, sum, sum_sq);
  // The crop the positions read, shifted, padded so that blocks of kLanes positions
  // never read past it.
  const int blocks = (w + kLanes - 1) / kLanes, crop_cols = blocks * kLanes + n_cols - 1;
  std::vector<float> crop(static_cast<std::size_t>(h + n_rows - 1) * crop_cols, 0.0f);
  for (int r = 0; r < h + n_rows - 1; ++r) {
    const float* I = image.ptr<float>(corners.y + r) + corners.x;
    for (int x = 0; x < w + n_cols - 1; ++x) crop[r * crop_cols + x] = I[x] - t_mean;
  }
  cv::Mat scores(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    float* out = scores.ptr<float>(y);
    for (int b = 0; b < blocks; ++b) {
      // kLanes neighbouring positions' cross terms held in registers over the template
      // (GCC's vector extension: SIMD on any target, unaligned loads through memcpy).
      Quad lo = {}, hi = {};
      for (int r = 0; r < n_rows; ++r) {
        const float* I = crop.data() + (y + r) * crop_cols + b * kLanes;
        const float* T = t0.data() + r * n_cols;
        for (int k = 0; k < n_cols; ++k) {
          Quad a, c;
          std::memcpy(&a, I + k, sizeof a);
          std::memcpy(&c, I + k + 4, sizeof c);
          lo += a * T[k], hi += c * T[k];
        }
      }
      for (int j = 0; j < kLanes && b * kLanes + j < w; ++j) out[b * kLanes + j] = j < 4 ? lo[j] : hi[j - 4];
    }
  }
  // Normalized: cross / (|I - mean(I)| |T - mean(T)|), -1 on a flat window.
  float* score = scores.ptr<float>(0);
  const double t_norm = std::sqrt(t_norm2), floor = 1e-9 * count;
#pragma omp simd
  for (int i = 0; i < w * h; ++i) {
    const double var = std::max(sum_sq[i] - sum[i] * sum[i] / count, 0.0);
    const double denominator = std::sqrt(var) * t_norm;
    score[i] = denominator > floor ? float(std::clamp(score[i] / denominator, -1.0, 1.0)) : -1.0f;
  }
  return scores;
}

std::vector<cv::Mat> BuildPatchPyramid(const cv::Mat& image, int levels) {
  std::vector<cv::Mat> pyramid{image};
  for (int l = 1; l < levels; ++l) {
    cv::Mat half;
    cv::pyrDown(pyramid.back(), half);
    pyramid.push_back(half);
  }
  return pyramid;
}

std::optional<PatchMatch> MatchPatch(const std::vector<cv::Mat>& pyramid, const cv::Mat& templ,
                                     const core::Vec2& predicted_px, int search_px, int levels) {
  const int n = templ.rows;
  const cv::Mat& image = pyramid.front();
  const int reach = search_px / 2 + 3;
  const cv::Rect window(int(std::floor(predicted_px.x())) - reach, int(std::floor(predicted_px.y())) - reach,
                        2 * reach + 1, 2 * reach + 1);
  if (window.x < 0 || window.y < 0 || window.br().x > image.cols || window.br().y > image.rows) return std::nullopt;
  std::vector<cv::Mat> T{templ};
  for (int l = 1; l < std::min<int>(levels, pyramid.size()); ++l) {
    const int side = (T.back().rows / 2) | 1;
    if (side < 5) break;
    cv::Mat t;
    cv::resize(T.back(), t, cv::Size(side, side), 0, 0, cv::INTER_AREA);
    T.push_back(t);
  }
  const int top = static_cast<int>(T.size()) - 1;
  const double scale = std::ldexp(1.0, -top);
  // The window's corners at the top level: the predicted centre +- half the free travel
  // (pixel i of level l covers full-resolution pixels 2^l i .. 2^l (i + 1) - 1).
  const core::Vec2 c = (predicted_px - core::Vec2::Constant(0.5 * (std::ldexp(1.0, top) - 1.0))) * scale;
  const double travel = 0.5 * (search_px - n) * scale, half_top = 0.5 * (T[top].rows - 1);
  cv::Mat scores;
  cv::Point scores_origin;
  auto best = BestIn(pyramid[top], T[top], int(std::ceil(c.x() - half_top - travel)),
                     int(std::ceil(c.y() - half_top - travel)), int(std::floor(c.x() - half_top + travel)),
                     int(std::floor(c.y() - half_top + travel)), scores, scores_origin);
  for (int l = top - 1; l >= 0 && best; --l) {
    const double h_above = 0.5 * (T[l + 1].rows - 1), h = 0.5 * (T[l].rows - 1);
    const int x = int(std::lround(2.0 * (best->first.x + h_above) + 0.5 - h)),
              y = int(std::lround(2.0 * (best->first.y + h_above) + 0.5 - h));
    best = BestIn(pyramid[l], T[l], x - 2, y - 2, x + 2, y + 2, scores, scores_origin);
  }
  if (!best) return std::nullopt;
  // The 3x3 scores about the full-resolution peak: from the last search's where the peak
  // is inside them, else scored again (none at the image's edge).
  const cv::Point at = best->first;
  PatchMatch m{core::Vec2(at.x + 0.5 * (n - 1), at.y + 0.5 * (n - 1)), best->second};
  const cv::Point in = at - scores_origin;
  cv::Mat nb;
  if (in.x >= 1 && in.y >= 1 && in.x + 1 < scores.cols && in.y + 1 < scores.rows) {
    nb = scores(cv::Rect(in.x - 1, in.y - 1, 3, 3));
  } else if (at.x >= 1 && at.y >= 1 && at.x + n < image.cols && at.y + n < image.rows) {
    nb = ZnccScores(image, templ, cv::Rect(at.x - 1, at.y - 1, 3, 3));
  }
  if (nb.rows == 3 && nb.cols == 3) {
    core::Mat3 s;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) s(r, k) = nb.at<float>(r, k);
    if (auto p = core::BiquadraticPeak(s); p) m.center_px += p->offset;
  }
  return m;
}

}  // namespace homing::tracker::vo
