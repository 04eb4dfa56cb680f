#include "homing/tracker/target/ncc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "homing/core/irls.hpp"
#include "homing/core/subpixel_peak.hpp"

namespace homing::tracker::target {
namespace {

struct Candidate {
  int x = 0, y = 0;  // top-left corner at this level
  double score = -2.0;
};

// The template's mean-removed values and their norm, for eq. 11.
struct PreparedTemplate {
  cv::Mat zero_mean;
  double norm = 0.0;
};
PreparedTemplate Prepare(const cv::Mat& templ) {
  PreparedTemplate p;
  p.zero_mean = templ - cv::mean(templ)[0];
  p.norm = std::sqrt(p.zero_mean.dot(p.zero_mean));
  return p;
}

double NccPrepared(const cv::Mat& image, const PreparedTemplate& t, int x, int y) {
  const int n = t.zero_mean.rows;
  double s = 0, s2 = 0, cross = 0;
  for (int r = 0; r < n; ++r) {
    const float* I = image.ptr<float>(y + r) + x;
    const float* T = t.zero_mean.ptr<float>(r);
    // The search's inner loop: the sums may be reassociated (omp simd), so it vectorises.
#pragma omp simd reduction(+ : s, s2, cross)
    for (int c = 0; c < n; ++c) {
      const double v = I[c];
      s += v, s2 += v * v, cross += v * T[c];
    }
  }
  const double var = s2 - s * s / (n * n);  // sum (I - mean)^2; cross already removes T's mean
  if (!(var > 1e-12) || !(t.norm > 1e-12)) return -1.0;
  return cross / (std::sqrt(var) * t.norm);
}

// The best `keep` local maxima of an exhaustive search over [x0, x1] x [y0, y1].
std::vector<Candidate> Exhaustive(const cv::Mat& image, const PreparedTemplate& t, int x0, int y0, int x1, int y1,
                                  int keep) {
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  cv::Mat score(h, w, CV_64F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) score.at<double>(y, x) = NccPrepared(image, t, x0 + x, y0 + y);
  std::vector<Candidate> peaks;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double v = score.at<double>(y, x);
      bool is_max = true;
      for (int dy = -1; dy <= 1 && is_max; ++dy)
        for (int dx = -1; dx <= 1 && is_max; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if ((dx || dy) && yy >= 0 && yy < h && xx >= 0 && xx < w && score.at<double>(yy, xx) > v) is_max = false;
        }
      if (is_max) peaks.push_back({x0 + x, y0 + y, v});
    }
  }
  std::sort(peaks.begin(), peaks.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  if (static_cast<int>(peaks.size()) > keep) peaks.resize(keep);
  return peaks;
}

// The search bounds (top-left corners) of a window centred at c at one level.
struct Bounds {
  int x0, y0, x1, y1;
  bool empty() const { return x1 < x0 || y1 < y0; }
};
Bounds SearchBounds(const cv::Mat& image, int n, const core::Vec2& c, double half_window) {
  const double half = 0.5 * (n - 1);
  Bounds b{int(std::ceil(c.x() - half_window - half)), int(std::ceil(c.y() - half_window - half)),
           int(std::floor(c.x() + half_window - half)), int(std::floor(c.y() + half_window - half))};
  b.x0 = std::max(b.x0, 0), b.y0 = std::max(b.y0, 0);
  b.x1 = std::min(b.x1, image.cols - n), b.y1 = std::min(b.y1, image.rows - n);
  return b;
}

std::expected<NccMatch, std::string> MatchInCrop(const cv::Mat& image, const cv::Mat& templ,
                                                 const core::Vec2& predicted_px, const NccParams& params);

// The image and its two gradients at one point, one set of weights (NaN outside).
void Bilinear3(const cv::Mat& a, const cv::Mat& b, const cv::Mat& c, double x, double y, float& va, float& vb,
               float& vc) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  if (ix < 0 || iy < 0 || ix + 1 >= a.cols || iy + 1 >= a.rows) {
    va = vb = vc = std::numeric_limits<float>::quiet_NaN();
    return;
  }
  const float fx = float(x - ix), fy = float(y - iy);
  const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  auto at = [&](const cv::Mat& m) {
    const float* r0 = m.ptr<float>(iy) + ix;
    const float* r1 = m.ptr<float>(iy + 1) + ix;
    return w00 * r0[0] + w01 * r0[1] + w10 * r1[0] + w11 * r1[1];
  };
  va = at(a), vb = at(b), vc = at(c);
}

// r_i = gain I(c + (1 + D) u_i) + offset - T(u_i) over the template's pixels (offsets
// u_i from its centre); state (cx, cy, gain, offset, d11, d12, d21, d22), the last four
// only when the fit is affine (the residual distortion the similarity warp of eqs. 6-10
// leaves: foreshortening that changes as the view of a rock face does).
template <int N>
struct GradientProblem {
  using State = Eigen::Matrix<double, N, 1>;
  const cv::Mat &image, &gx, &gy, &templ;
  const cv::Mat& sqrt_weight;  // per template pixel, CV_64F (all 1: unweighted)

  void Evaluate(const State& p, Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
    const int n = templ.rows;
    const double half = 0.5 * (n - 1);
    r.resize(n * n);
    J.resize(n * n, N);
    for (int v = 0, i = 0; v < n; ++v) {
      for (int u = 0; u < n; ++u, ++i) {
        const double du = u - half, dv = v - half;
        double x = p[0] + du, y = p[1] + dv;
        if constexpr (N == 8) x += p[4] * du + p[5] * dv, y += p[6] * du + p[7] * dv;
        float I, Gx, Gy;
        Bilinear3(image, gx, gy, x, y, I, Gx, Gy);
        const double ix = p[2] * Gx, iy = p[2] * Gy;
        r[i] = p[2] * I + p[3] - templ.at<float>(v, u);  // NaN outside: IRLS drops it
        J(i, 0) = ix, J(i, 1) = iy, J(i, 2) = I, J(i, 3) = 1.0;
        if constexpr (N == 8) J(i, 4) = ix * du, J(i, 5) = ix * dv, J(i, 6) = iy * du, J(i, 7) = iy * dv;
        const double w = sqrt_weight.at<double>(v, u);
        r[i] *= w;
        J.row(i) *= w;
      }
    }
  }
  State Retract(const State& p, const Eigen::VectorXd& d) const { return p + d; }
};

// The fit may move this far from the biquadratic point: under a view change the
// similarity warp leaves (a 15 deg crab step on an oblique rock face) the 3x3 score peak
// is itself biased by over a pixel, and the fit's answer lies that far away (crab.yaml:
// fits 1.1-2.1 px away were rejected at 1 px, and the peak's error then stood).
constexpr double kMaxFitTravelPx = 2.5;
// The affine fit's largest distortion entry: cos(45 + 15 deg) / cos(45 deg) = 0.71 is
// a 29 % compression for a face at 45 deg turned by one 15 deg step.
constexpr double kMaxFitDistortion = 0.5;

// The fit from the biquadratic point `start` (crop coordinates): the template centre's
// position, if the fit converged within kMaxFitTravelPx (and, affine, with a distortion
// under kMaxFitDistortion).
template <int N>
std::optional<core::Vec2> RefineByGradient(const cv::Mat& image, const cv::Mat& templ, const core::Vec2& start,
                                           double sigma_px) {
  // sqrt of the Gaussian weight exp(-|u|^2 / (2 sigma^2)): least squares squares it.
  cv::Mat sqrt_weight(templ.size(), CV_64F, cv::Scalar(1.0));
  if (sigma_px > 0.0) {
    const double half = 0.5 * (templ.rows - 1);
    for (int v = 0; v < templ.rows; ++v)
      for (int u = 0; u < templ.cols; ++u)
        sqrt_weight.at<double>(v, u) =
            std::exp(-((u - half) * (u - half) + (v - half) * (v - half)) / (4.0 * sigma_px * sigma_px));
  }
  cv::Mat gx, gy;
  cv::Sobel(image, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(image, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  // Gauss-Newton from within a pixel converges in a few steps; plain least squares (the
  // NCC score has already vetted the match, and a robust scale costs a median per step).
  core::IrlsOptions o;
  o.levenberg_marquardt = false;
  o.robust = false;
  o.max_iterations = 8;
  o.step_tolerance = 1e-4;
  typename GradientProblem<N>::State x0 = GradientProblem<N>::State::Zero();
  x0[0] = start.x(), x0[1] = start.y(), x0[2] = 1.0;
  const auto sol = core::SolveIrls(GradientProblem<N>{image, gx, gy, templ, sqrt_weight}, x0, o);
  if (sol.failed || !sol.x.allFinite() || !(sol.x[2] > 0.2 && sol.x[2] < 5.0)) return std::nullopt;
  if constexpr (N == 8) {
    if (sol.x.template tail<4>().cwiseAbs().maxCoeff() > kMaxFitDistortion) return std::nullopt;
  }
  const core::Vec2 c = sol.x.template head<2>();
  if ((c - start).norm() > kMaxFitTravelPx) return std::nullopt;
  return c;
}

}  // namespace

std::expected<NccParams::Subpixel, std::string> ParseSubpixel(const std::string& name) {
  if (name == "biquadratic") return NccParams::Subpixel::kBiquadratic;
  if (name == "gradient") return NccParams::Subpixel::kGradient;
  if (name == "gradient_affine") return NccParams::Subpixel::kGradientAffine;
  return std::unexpected(
      fmt::format("unknown subpixel method '{}' (one of: biquadratic, gradient, gradient_affine)", name));
}

std::string_view ToString(NccParams::Subpixel subpixel) {
  switch (subpixel) {
    case NccParams::Subpixel::kBiquadratic:
      return "biquadratic";
    case NccParams::Subpixel::kGradient:
      return "gradient";
    case NccParams::Subpixel::kGradientAffine:
      return "gradient_affine";
  }
  return "?";
}

double NccAt(const cv::Mat& image, const cv::Mat& templ, int x, int y) {
  return NccPrepared(image, Prepare(templ), x, y);
}

std::expected<NccMatch, std::string> MatchNcc(const cv::Mat& image, const cv::Mat& templ,
                                              const core::Vec2& predicted_px, const NccParams& params) {
  if (image.type() != CV_32F || templ.type() != CV_32F || templ.rows != templ.cols || templ.rows % 2 == 0) {
    return std::unexpected(std::string("MatchNcc: CV_32F image and an odd square CV_32F template"));
  }
  // Only the search window and the template's reach around it, so the pyramid costs
  // the window, not the image; coordinates below are the crop's (origin added back).
  const int reach = (params.search_px + templ.rows) / 2 + 2 * params.refine_px + 4;
  const cv::Rect roi = cv::Rect(int(std::floor(predicted_px.x())) - reach, int(std::floor(predicted_px.y())) - reach,
                                2 * reach + 1, 2 * reach + 1) &
                       cv::Rect(0, 0, image.cols, image.rows);
  if (roi.width < templ.cols + 2 || roi.height < templ.rows + 2) {
    return std::unexpected(std::string("the search window leaves the image"));
  }
  const core::Vec2 origin(roi.x, roi.y);
  auto m = MatchInCrop(image(roi), templ, predicted_px - origin, params);
  if (m) m->center_px += origin, m->integer_px += origin;
  return m;
}

namespace {
std::expected<NccMatch, std::string> MatchInCrop(const cv::Mat& image, const cv::Mat& templ,
                                                 const core::Vec2& predicted_px, const NccParams& params) {
  std::vector<cv::Mat> I, T;
  BuildMatchPyramids(image, templ, params.levels, I, T);
  const int top = static_cast<int>(I.size()) - 1;
  const double scale = std::ldexp(1.0, -top);
  const int n_top = T[top].rows;
  const Bounds b = SearchBounds(I[top], n_top, predicted_px * scale, 0.5 * (params.search_px - templ.rows) * scale);
  if (b.empty()) return std::unexpected(std::string("the search window leaves the image"));
  std::vector<Candidate> cands = Exhaustive(I[top], Prepare(T[top]), b.x0, b.y0, b.x1, b.y1, params.candidates);
  for (int l = top - 1; l >= 0; --l) {
    const PreparedTemplate t = Prepare(T[l]);
    const double half_top = 0.5 * (T[l + 1].rows - 1);
    for (Candidate& c : cands) {  // corner at l+1 -> centre -> centre at l -> corner at l
      const core::Vec2 centre = 2.0 * core::Vec2(c.x + half_top, c.y + half_top);
      const Bounds r = SearchBounds(I[l], T[l].rows, centre, params.refine_px);
      if (r.empty()) {
        c.score = -2.0;
        continue;
      }
      const auto best = Exhaustive(I[l], t, r.x0, r.y0, r.x1, r.y1, 1);
      c = best.empty() ? Candidate{} : best.front();
    }
  }
  const auto best = std::max_element(cands.begin(), cands.end(),
                                     [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  if (best == cands.end() || best->score < -1.0) return std::unexpected(std::string("no NCC peak"));
  // Subpixel: the biquadratic peak of the 3x3 scores around the integer maximum.
  const PreparedTemplate t = Prepare(templ);
  core::Mat3 nb;
  bool inside = best->x > 0 && best->y > 0 && best->x + templ.cols < image.cols && best->y + templ.rows < image.rows;
  for (int dy = -1; dy <= 1 && inside; ++dy)
    for (int dx = -1; dx <= 1; ++dx) nb(dy + 1, dx + 1) = NccPrepared(image, t, best->x + dx, best->y + dy);
  const double half = 0.5 * (templ.rows - 1);
  NccMatch m{core::Vec2(best->x + half, best->y + half), core::Vec2(best->x + half, best->y + half), best->score};
  if (inside) {
    if (auto p = core::BiquadraticPeak(nb); p) m.center_px += p->offset;
  }
  if (params.subpixel != NccParams::Subpixel::kBiquadratic) {
    // Only the template's reach around the peak (plus the fit's pixel of travel).
    const int reach = templ.rows / 2 + 4;
    const cv::Rect roi = cv::Rect(int(std::floor(m.center_px.x())) - reach, int(std::floor(m.center_px.y())) - reach,
                                  2 * reach + 2, 2 * reach + 2) &
                         cv::Rect(0, 0, image.cols, image.rows);
    const core::Vec2 origin(roi.x, roi.y);
    const cv::Mat crop = image(roi).clone();
    const core::Vec2 start = m.center_px - origin;
    const auto c = params.subpixel == NccParams::Subpixel::kGradientAffine
                       ? RefineByGradient<8>(crop, templ, start, params.subpixel_sigma_px)
                       : RefineByGradient<4>(crop, templ, start, params.subpixel_sigma_px);
    if (c) {
      m.center_px = *c + origin;
      m.gradient_refined = true;
    }
  }
  return m;
}

}  // namespace

void BuildMatchPyramids(const cv::Mat& image, const cv::Mat& templ, int levels, std::vector<cv::Mat>& image_levels,
                        std::vector<cv::Mat>& templ_levels) {
  image_levels = {image}, templ_levels = {templ};
  for (int l = 1; l < levels; ++l) {
    const int side = (templ_levels.back().rows / 2) | 1;
    if (side < 5) break;
    cv::Mat i, t;
    cv::pyrDown(image_levels.back(), i);
    cv::resize(templ_levels.back(), t, cv::Size(side, side), 0, 0, cv::INTER_AREA);
    image_levels.push_back(i), templ_levels.push_back(t);
  }
}

cv::Mat WarpTemplate(const cv::Mat& image, const core::Vec2& center_px, double scale, double roll_rad, int size) {
  // Template pixel u (from its centre) shows the old image at c + R(-roll) u / scale.
  const double c = std::cos(roll_rad) / scale, s = std::sin(roll_rad) / scale;
  const double half = 0.5 * (size - 1);
  const double reach = std::sqrt(2.0) * half / scale + 2.0;
  if (center_px.x() - reach < 0 || center_px.y() - reach < 0 || center_px.x() + reach > image.cols - 1 ||
      center_px.y() + reach > image.rows - 1) {
    return {};
  }
  // dst(u) = src(M u): M maps template coordinates to image coordinates.
  cv::Mat M =
      (cv::Mat_<double>(2, 3) << c, s, center_px.x() - c * half - s * half, -s, c, center_px.y() + s * half - c * half);
  cv::Mat out;
  cv::warpAffine(image, out, M, cv::Size(size, size), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace homing::tracker::target
