#include "homing/tracker/target/affine_refiner.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "homing/core/irls.hpp"

namespace homing::tracker::target {
namespace {

using Params8 = Eigen::Matrix<double, 8, 1>;  // a11 a12 a21 a22 tx ty gain offset

float Bilinear(const cv::Mat& m, double x, double y) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  if (ix < 0 || iy < 0 || ix + 1 >= m.cols || iy + 1 >= m.rows) return std::numeric_limits<float>::quiet_NaN();
  const float fx = float(x - ix), fy = float(y - iy);
  const float* a = m.ptr<float>(iy) + ix;
  const float* b = m.ptr<float>(iy + 1) + ix;
  return (1 - fy) * ((1 - fx) * a[0] + fx * a[1]) + fy * ((1 - fx) * b[0] + fx * b[1]);
}

// One pyramid level of the image and its gradients.
struct Level {
  cv::Mat image, gx, gy;
};

// r_i = gain * I(A u_i + t) + offset - T(u_i) over the template's pixels u_i (offsets
// from its centre, in template pixels).
struct AffineProblem {
  using State = Params8;
  const Level& level;
  const cv::Mat& templ;

  void Evaluate(const State& p, Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
    const int n = templ.rows;
    const double half = 0.5 * (n - 1);
    r.resize(n * n);
    J.resize(n * n, 8);
    for (int v = 0, i = 0; v < n; ++v) {
      for (int u = 0; u < n; ++u, ++i) {
        const double du = u - half, dv = v - half;
        const double x = p[0] * du + p[1] * dv + p[4], y = p[2] * du + p[3] * dv + p[5];
        const float I = Bilinear(level.image, x, y);
        const double gx = p[6] * Bilinear(level.gx, x, y), gy = p[6] * Bilinear(level.gy, x, y);
        r[i] = p[6] * I + p[7] - templ.at<float>(v, u);  // NaN outside the image: IRLS drops it
        J.row(i) << gx * du, gx * dv, gy * du, gy * dv, gx, gy, I, 1.0;
      }
    }
  }
  State Retract(const State& p, const Eigen::VectorXd& d) const { return p + d; }
};

// eq. 11 of the template against the image resampled under the warp.
double WarpedNcc(const Level& level, const cv::Mat& templ, const Params8& p) {
  const int n = templ.rows;
  const double half = 0.5 * (n - 1);
  double si = 0, si2 = 0, st = 0, st2 = 0, sit = 0;
  for (int v = 0; v < n; ++v) {
    for (int u = 0; u < n; ++u) {
      const double du = u - half, dv = v - half;
      const double I = Bilinear(level.image, p[0] * du + p[1] * dv + p[4], p[2] * du + p[3] * dv + p[5]);
      if (!std::isfinite(I)) return -1.0;
      const double T = templ.at<float>(v, u);
      si += I, si2 += I * I, st += T, st2 += T * T, sit += I * T;
    }
  }
  const double m = n * n, vi = si2 - si * si / m, vt = st2 - st * st / m;
  if (!(vi > 1e-12 && vt > 1e-12)) return -1.0;
  return (sit - si * st / m) / std::sqrt(vi * vt);
}

// One template, coarse to fine: from one level above the one where the warp's scale is
// near 1 down to that one (finer levels would sample the image more densely than the
// template has detail, adding aliasing rather than accuracy).
std::optional<std::pair<Params8, double>> MatchStage(const std::vector<Level>& pyramid, const cv::Mat& templ, Params8 p,
                                                     const AffineRefinerParams& params) {
  const double scale = std::sqrt(std::abs(p[0] * p[3] - p[1] * p[2]));
  const int top = std::clamp(static_cast<int>(std::floor(std::log2(std::max(scale, 1.0)))), 0,
                             static_cast<int>(pyramid.size()) - 1);
  core::IrlsOptions o;
  o.max_iterations = params.max_iterations;
  o.step_tolerance = 1e-6;
  o.estimator.kind = core::MEstimator::kHuber;
  for (int l = std::min(top + 1, static_cast<int>(pyramid.size()) - 1); l >= top; --l) {
    const double f = std::ldexp(1.0, -l);
    Params8 q = p;
    q.head<6>() *= f;  // image coordinates of level l
    const auto sol = core::SolveIrls(AffineProblem{pyramid[l], templ}, q, o);
    if (sol.failed || !sol.x.allFinite()) return std::nullopt;
    p = sol.x;
    p.head<6>() /= f;
  }
  Params8 at_top = p;
  at_top.head<6>() *= std::ldexp(1.0, -top);
  const double ncc = WarpedNcc(pyramid[top], templ, at_top);
  return std::pair{p, ncc};
}

}  // namespace

OriginalTemplates CutOriginalTemplates(const cv::Mat& image, const core::Vec2& center_px,
                                       const AffineRefinerParams& params) {
  OriginalTemplates t;
  for (int n : params.template_sizes_px) {
    cv::Mat patch;
    cv::getRectSubPix(image, cv::Size(n, n), cv::Point2f(float(center_px.x()), float(center_px.y())), patch, CV_32F);
    t.patches.push_back(patch);
  }
  return t;
}

AffineRefinement RefineAffine(const cv::Mat& image, const OriginalTemplates& templates, const core::Vec2& seed_px,
                              const Eigen::Matrix2d& A0, const AffineRefinerParams& params) {
  // Only the neighbourhood the largest template can reach under the predicted warp.
  const int largest = templates.patches.empty() ? 0 : templates.patches.front().rows;
  const double reach = 0.75 * largest * A0.norm() + params.max_correction_px + 8.0;
  const cv::Rect roi = cv::Rect(int(seed_px.x() - reach), int(seed_px.y() - reach), int(2 * reach), int(2 * reach)) &
                       cv::Rect(0, 0, image.cols, image.rows);
  AffineRefinement out;
  out.center_px = seed_px, out.A = A0;
  if (roi.width < 16 || roi.height < 16) return out;
  const core::Vec2 origin(roi.x, roi.y);
  std::vector<Level> pyramid(1);
  pyramid[0].image = image(roi);
  for (int l = 1; l <= params.max_pyramid_level && pyramid.back().image.rows >= 32; ++l) {
    Level next;
    cv::pyrDown(pyramid.back().image, next.image);
    pyramid.push_back(next);
  }
  for (Level& L : pyramid) {  // central differences, per pixel
    cv::Sobel(L.image, L.gx, CV_32F, 1, 0, 1, 0.5);
    cv::Sobel(L.image, L.gy, CV_32F, 0, 1, 1, 0.5);
  }
  Params8 p;
  p << A0(0, 0), A0(0, 1), A0(1, 0), A0(1, 1), seed_px.x() - origin.x(), seed_px.y() - origin.y(), 1.0, 0.0;
  double last_ncc = -1.0;
  for (const cv::Mat& templ : templates.patches) {
    const auto stage = MatchStage(pyramid, templ, p, params);
    // Verified: a good score, better than the stage before, near its seed.
    if (!stage || stage->second < params.min_ncc || stage->second < last_ncc - 0.02 ||
        (stage->first.segment<2>(4) - p.segment<2>(4)).norm() > params.max_correction_px) {
      continue;  // keep the previous result; the next (smaller) template starts from it
    }
    p = stage->first;
    last_ncc = stage->second;
    ++out.stages_passed;
    out.center_px = p.segment<2>(4) + origin;
    out.A << p[0], p[1], p[2], p[3];
    out.ncc = last_ncc;
  }
  return out;
}

}  // namespace homing::tracker::target
