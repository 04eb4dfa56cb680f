#include "homing/tracker/vo/visual_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/core.h>
#include <Eigen/Geometry>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "homing/core/svd.hpp"  // Umeyama decomposes with core's 3 x 3 instantiation
#include "homing/tracker/pose_optimizer.hpp"
#include "homing/tracker/vo/patch_match.hpp"
#include "homing/tracker/vo/stereo_motion_modality.hpp"

namespace homing::tracker::vo {

std::expected<void, core::InputError> VoParams::Validate() const {
  if (auto f = features.Validate(); !f) return std::unexpected(core::Within("features", f.error()));
  if (auto s = stereo.Validate(); !s) return std::unexpected(core::Within("stereo", s.error()));
  if (track_template_px < 5 || track_template_px > 41 || track_template_px % 2 == 0)
    return std::unexpected(
        core::FieldError("track_template_px", fmt::format("must be odd, 5..41 (got {})", track_template_px)));
  if (first_pass_template_px < 5 || first_pass_template_px > 41 || first_pass_template_px % 2 == 0)
    return std::unexpected(
        core::FieldError("first_pass_template_px", fmt::format("must be odd, 5..41 (got {})", first_pass_template_px)));
  if (track_search_px < std::max(track_template_px, first_pass_template_px) || track_search_px > 801 ||
      track_search_px % 2 == 0)
    return std::unexpected(core::FieldError(
        "track_search_px", fmt::format("must be odd, the templates' sides..801 (got {})", track_search_px)));
  if (!(neighbour_px >= 0.0 && neighbour_px <= 5000.0))
    return std::unexpected(
        core::FieldError("neighbour_px", fmt::format("must be in [0, 5000] (got {})", neighbour_px)));
  if (!(neighbour_span_px >= 2.0 && neighbour_span_px <= stereo.match.max_disparity_px))
    return std::unexpected(core::FieldError(
        "neighbour_span_px", fmt::format("must be in [2, stereo max_disparity_px] (got {})", neighbour_span_px)));
  if (first_pass_points < 3 || first_pass_points > 10000)
    return std::unexpected(
        core::FieldError("first_pass_points", fmt::format("must be 3..10000 (got {})", first_pass_points)));
  if (refine_search_px < track_template_px + 2 || refine_search_px > track_search_px || refine_search_px % 2 == 0)
    return std::unexpected(core::FieldError(
        "refine_search_px",
        fmt::format("must be odd, track_template_px + 2..track_search_px (got {})", refine_search_px)));
  if (track_levels < 1 || track_levels > 5)
    return std::unexpected(core::FieldError("track_levels", fmt::format("must be 1..5 (got {})", track_levels)));
  if (!(min_track_score > -1.0 && min_track_score < 1.0))
    return std::unexpected(
        core::FieldError("min_track_score", fmt::format("must be in (-1, 1) (got {})", min_track_score)));
  if (ransac_iterations < 1 || ransac_iterations > 100000)
    return std::unexpected(
        core::FieldError("ransac_iterations", fmt::format("must be 1..100000 (got {})", ransac_iterations)));
  if (!(ransac_threshold_px > 0.0 && ransac_threshold_px <= 50.0))
    return std::unexpected(
        core::FieldError("ransac_threshold_px", fmt::format("must be in (0, 50] (got {})", ransac_threshold_px)));
  if (!(pixel_sigma_px > 0.0 && pixel_sigma_px <= 10.0))
    return std::unexpected(
        core::FieldError("pixel_sigma_px", fmt::format("must be in (0, 10] (got {})", pixel_sigma_px)));
  if (auto e = estimator.Validate(); !e) return std::unexpected(core::Within("estimator", e.error()));
  if (max_iterations < 1 || max_iterations > 100)
    return std::unexpected(core::FieldError("max_iterations", fmt::format("must be 1..100 (got {})", max_iterations)));
  if (min_inliers < 3 || min_inliers > 10000)
    return std::unexpected(core::FieldError("min_inliers", fmt::format("must be 3..10000 (got {})", min_inliers)));
  for (auto [name, v, hi] : {std::tuple{"max_correction_m", max_correction_m, 100.0},
                             {"max_correction_step_fraction", max_correction_step_fraction, 100.0},
                             {"max_correction_deg", max_correction_deg, 180.0},
                             {"max_sigma_m", max_sigma_m, 100.0},
                             {"max_sigma_deg", max_sigma_deg, 180.0}}) {
    if (!(v >= 0.0 && v <= hi))
      return std::unexpected(core::FieldError(name, fmt::format("must be in [0, {}] (got {})", hi, v)));
  }
  return {};
}

std::string_view ToString(VoFailure failure) {
  switch (failure) {
    case VoFailure::kNone:
      return "none";
    case VoFailure::kTooFewPoints:
      return "too_few_points";
    case VoFailure::kTooFewInliers:
      return "too_few_inliers";
    case VoFailure::kCorrectionTooLarge:
      return "correction_too_large";
    case VoFailure::kCovarianceTooWide:
      return "covariance_too_wide";
    case VoFailure::kNotConverged:
      return "not_converged";
  }
  return "unknown";
}

namespace {

std::vector<StereoPoint> Triangulate(const StereoFrame& frame, const std::vector<core::Vec2>& pixels,
                                     const StereoParams& params) {
  std::vector<StereoPoint> out;
  out.reserve(pixels.size());
  for (const core::Vec2& px : pixels) {
    if (auto p = TriangulateFeature(frame, px, params)) out.push_back(*p);
  }
  return out;
}

// The keyframe's patch about p0 as the new left camera should see it (a template that
// keeps its correlation over a step that scales, shears and turns the view): the patch
// taken as fronto-parallel in the old view, its image offsets mapped through the
// predicted motion into the new one (A = J1 R J0^+, 2x2). Empty where it leaves the image.
cv::Mat PredictedTemplate(const VoKeyframe& previous, const StereoPoint& p0, const core::PlacedCamera& left1,
                          const core::SE3& r1Mr0, int n) {
  const auto j0 = previous.cams.left.Project(p0.p_f);
  const auto j1 = left1.Project(r1Mr0 * p0.p_f);
  if (!j0 || !j1) return {};
  const Eigen::Matrix<double, 3, 2> J0_pinv =
      j0->J_pixel_point.transpose() * (j0->J_pixel_point * j0->J_pixel_point.transpose()).inverse();
  const Eigen::Matrix2d A = j1->J_pixel_point * r1Mr0.rotation() * J0_pinv;
  if (!(std::abs(A.determinant()) > 1e-3) || !A.allFinite()) return {};
  const Eigen::Matrix2d Ainv = A.inverse();
  const double half = 0.5 * (n - 1);
  const Eigen::Vector2d origin = p0.left_px - Ainv * Eigen::Vector2d(half, half);
  const double reach = Ainv.cwiseAbs().rowwise().sum().maxCoeff() * half + 2.0;
  const cv::Mat& img = previous.left;
  if (p0.left_px.x() - reach < 0 || p0.left_px.y() - reach < 0 || p0.left_px.x() + reach > img.cols - 1 ||
      p0.left_px.y() + reach > img.rows - 1) {
    return {};
  }
  // Bilinear samples of the old image at origin + Ainv (u, v) (inside: checked above).
  cv::Mat out(n, n, CV_32F);
  for (int v = 0; v < n; ++v) {
    float* row = out.ptr<float>(v);
    for (int u = 0; u < n; ++u) {
      const Eigen::Vector2d q = origin + Ainv * Eigen::Vector2d(u, v);
      const int x = static_cast<int>(q.x()), y = static_cast<int>(q.y());
      const float fx = float(q.x() - x), fy = float(q.y() - y);
      const float* a = img.ptr<float>(y) + x;
      const float* b = img.ptr<float>(y + 1) + x;
      row[u] = (1 - fy) * ((1 - fx) * a[0] + fx * a[1]) + fy * ((1 - fx) * b[0] + fx * b[1]);
    }
  }
  return out;
}

// Each keyframe point found again in the new pair (seed 003 2.1 step 2: projected through
// the odometry's motion, re-found by correlation, triangulated again).
// The points not yet `found`, in `order`, until `enough` more are matched; search_px and
// levels of this pass.
void TrackIntoPair(const VoKeyframe& previous, const StereoFrame& current, const std::vector<cv::Mat>& left_pyramid,
                   const core::SE3& r1Mr0_predicted, const VoParams& params, int n, int search_px, int levels,
                   const std::vector<std::size_t>& order, std::size_t enough, std::vector<bool>& found,
                   std::vector<MotionMatch>& out, int& tracked) {
  const std::size_t goal = out.size() + enough;
  const double margin = 0.5 * n + 2.0;
  for (std::size_t i : order) {
    if (out.size() >= goal) break;
    if (found[i]) continue;
    const StereoPoint& p0 = previous.points[i];
    const core::Vec3 q = r1Mr0_predicted * p0.p_f;
    const auto predicted = current.left_cam.Project(q);
    if (!predicted || !current.left_cam.model.InImage(predicted->pixel, margin)) continue;
    const cv::Mat templ = PredictedTemplate(previous, p0, current.left_cam, r1Mr0_predicted, n);
    if (templ.empty()) continue;
    const auto m = MatchPatch(left_pyramid, templ, predicted->pixel, search_px, levels);
    if (!m || !(m->score >= params.min_track_score) || !current.left_cam.model.InImage(m->center_px, margin)) continue;
    ++tracked;
    const auto ray = current.left_cam.Unproject(m->center_px);
    if (!ray) continue;
    const double range = (q - ray->origin).norm();
    if (auto p1 = TriangulateFeature(current, m->center_px, params.stereo, range)) {
      out.push_back({p0, *p1});
      found[i] = true;
    }
  }
}

bool Fits(const StereoCameras& cams1, const core::SE3& r1Mr0, const MotionMatch& m, double threshold_px) {
  const core::Vec3 q = r1Mr0 * m.in0.p_f;
  const auto l = cams1.left.Project(q), r = cams1.right.Project(q);
  return l && r && (l->pixel - m.in1.left_px).norm() <= threshold_px &&
         (r->pixel - m.in1.right_px).norm() <= threshold_px;
}

core::SE3 RigidFit(const std::vector<MotionMatch>& matches, const std::vector<int>& use) {
  Eigen::Matrix3Xd src(3, use.size()), dst(3, use.size());
  for (std::size_t k = 0; k < use.size(); ++k) {
    src.col(k) = matches[use[k]].in0.p_f;
    dst.col(k) = matches[use[k]].in1.p_f;
  }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, false);
  return core::SE3(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>());
}

std::vector<int> Inliers(const StereoCameras& cams1, const core::SE3& r1Mr0, const std::vector<MotionMatch>& matches,
                         double threshold_px) {
  std::vector<int> in;
  for (int i = 0; i < static_cast<int>(matches.size()); ++i) {
    if (Fits(cams1, r1Mr0, matches[i], threshold_px)) in.push_back(i);
  }
  return in;
}

// RANSAC over 3-point rigid fits, then the least-squares fit of the best set's inliers
// (seed 003 2.1 step 3, first stage).
std::pair<core::SE3, std::vector<int>> RansacMotion(const StereoCameras& cams1, const std::vector<MotionMatch>& matches,
                                                    const VoParams& params) {
  std::mt19937_64 rng(params.ransac_seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(matches.size()) - 1);
  std::vector<int> best;
  core::SE3 best_motion;
  // Adaptive: stop once a clean sample of three would have been drawn with 99.9 %
  // probability at the best set's inlier ratio (at most ransac_iterations).
  int needed = params.ransac_iterations;
  for (int it = 0; it < std::min(needed, params.ransac_iterations); ++it) {
    const int a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const core::SE3 T = RigidFit(matches, {a, b, c});
    if (!T.translation().allFinite() || !T.rotation().allFinite()) continue;
    auto in = Inliers(cams1, T, matches, params.ransac_threshold_px);
    if (in.size() <= best.size()) continue;
    best = std::move(in), best_motion = T;
    const double w = static_cast<double>(best.size()) / static_cast<double>(matches.size());
    const double clean = std::pow(w, 3);
    if (clean >= 1.0 - 1e-12) break;
    needed = std::max(8, static_cast<int>(std::ceil(std::log(1e-3) / std::log(1.0 - clean))));
  }
  if (best.size() < 3) return {best_motion, best};
  const core::SE3 refit = RigidFit(matches, best);
  auto in = Inliers(cams1, refit, matches, params.ransac_threshold_px);
  if (in.size() >= best.size()) return {refit, in};
  return {best_motion, best};
}

VoFailure FailureTest(const VoUpdate& u, const core::SE3& predicted, const VoParams& params) {
  if (u.inliers < params.min_inliers) return VoFailure::kTooFewInliers;
  const core::SE3 correction = u.r1Mr0 * predicted.Inverse();
  const double step_m = predicted.translation().norm();
  if (correction.translation().norm() > params.max_correction_m + params.max_correction_step_fraction * step_m ||
      correction.ThetaU().norm() > params.max_correction_deg * std::numbers::pi / 180.0) {
    return VoFailure::kCorrectionTooLarge;
  }
  // The covariance is symmetric: its blocks' largest eigenvalue by the self-adjoint solver.
  const double sigma_m =
      std::sqrt(u.covariance.topLeftCorner<3, 3>().selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff());
  const double sigma_rad =
      std::sqrt(u.covariance.bottomRightCorner<3, 3>().selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff());
  if (!(sigma_m <= params.max_sigma_m) || !(sigma_rad <= params.max_sigma_deg * std::numbers::pi / 180.0)) {
    return VoFailure::kCovarianceTooWide;
  }
  return VoFailure::kNone;
}

// The next keyframe: the inliers as the new pair saw them, and new points in the blocks
// they leave short.
VoKeyframe NextKeyframe(const StereoFrame& current, const std::vector<MotionMatch>& matches,
                        const std::vector<int>& inliers, const VoParams& params) {
  VoKeyframe next{current.left, {current.left_cam, current.right_cam}, {}};
  std::vector<core::Vec2> kept;
  for (int i : inliers) next.points.push_back(matches[i].in1), kept.push_back(matches[i].in1.left_px);
  // A new point's stereo search starts at its nearest kept neighbour's range (the
  // terrain is continuous at the blocks' scale) over neighbour_span_px; a point with no
  // neighbour within neighbour_px searches the whole range.
  StereoParams near = params.stereo;
  near.predicted_span_px = params.neighbour_span_px;
  for (const core::Vec2& px : DetectFeatures(current.left, params.features, kept)) {
    const StereoPoint* nearest = nullptr;
    double best = params.neighbour_px * params.neighbour_px;
    for (const StereoPoint& p : next.points) {
      const double d = (p.left_px - px).squaredNorm();
      if (d < best) best = d, nearest = &p;
    }
    std::optional<double> range;
    if (nearest) {
      if (const auto ray = current.left_cam.Unproject(px)) range = (nearest->p_f - ray->origin).norm();
    }
    if (auto p = TriangulateFeature(current, px, range ? near : params.stereo, range)) next.points.push_back(*p);
  }
  return next;
}

// The motion from the matches: RANSAC of 3-point fits, then the robust ML refinement of
// the inliers' reprojections through the one optimizer, then the failure test. Returns
// the inliers; fills u's motion, covariance and failure.
std::vector<int> EstimateMotion(const StereoCameras& cams0, const StereoCameras& cams1,
                                const std::vector<MotionMatch>& matches, const core::SE3& r1Mr0_predicted,
                                const VoParams& params, VoUpdate& u) {
  if (u.matched < std::max(3, params.min_inliers)) {
    u.failure = VoFailure::kTooFewPoints;
    return {};
  }
  auto [ls, inliers] = RansacMotion(cams1, matches, params);
  u.inliers = static_cast<int>(inliers.size());
  if (u.inliers < 3) {
    u.failure = VoFailure::kTooFewInliers;
    return inliers;
  }
  std::vector<MotionMatch> used;
  for (int i : inliers) used.push_back(matches[i]);
  StereoMotionModality modality(cams0, cams1, std::move(used), params.pixel_sigma_px, params.estimator);
  const ResidualBlock* const m[] = {&modality};
  // Converged when a step moves the residuals' rms by under 1e-3 (of a sigma).
  const PoseSolution sol = OptimizePose(m, ls, {.max_iterations = params.max_iterations, .convergence_px = 1e-3});
  u.r1Mr0 = sol.failed ? ls : sol.pose;
  u.covariance = sol.covariance, u.iterations = sol.iterations, u.residual_rms_px = sol.residual_rms;
  u.failure = sol.failed ? VoFailure::kNotConverged : FailureTest(u, r1Mr0_predicted, params);
  return inliers;
}

}  // namespace

VoKeyframe MakeKeyframe(const StereoFrame& frame, const VoParams& params) {
  return {frame.left,
          {frame.left_cam, frame.right_cam},
          Triangulate(frame, DetectFeatures(frame.left, params.features), params.stereo)};
}

VoUpdate UpdateVisualOdometry(const VoKeyframe& previous, const StereoFrame& current, const core::SE3& r1Mr0_predicted,
                              const VoParams& params) {
  VoUpdate u;
  u.r1Mr0 = r1Mr0_predicted;
  u.keyframe_points = static_cast<int>(previous.points.size());
  u.tracked = 0;
  // Two passes: an even sample of the points over the wide window about the wheels'
  // prediction (a slip the wheels did not see moves the view), then every other point
  // over a narrow one about the first pass's motion.
  std::vector<bool> found(previous.points.size(), false);
  std::vector<MotionMatch> matches;
  const StereoCameras cams1{current.left_cam, current.right_cam};
  // Interleaved (every stride-th point first): the first pass's matches spread over the image.
  const std::size_t n = previous.points.size();
  const std::size_t stride = std::max<std::size_t>(1, n / params.first_pass_points);
  std::vector<std::size_t> order;
  for (std::size_t start = 0; start < stride; ++start)
    for (std::size_t i = start; i < n; i += stride) order.push_back(i);
  const std::vector<cv::Mat> left_pyramid = BuildPatchPyramid(current.left, params.track_levels);
  TrackIntoPair(previous, current, left_pyramid, r1Mr0_predicted, params, params.first_pass_template_px,
                params.track_search_px, params.track_levels, order, params.first_pass_points, found, matches,
                u.tracked);
  bool narrowed = false;
  if (static_cast<int>(matches.size()) >= std::max(3, params.min_inliers)) {
    const auto [first, first_inliers] = RansacMotion(cams1, matches, params);
    if (static_cast<int>(first_inliers.size()) >= params.min_inliers) {
      TrackIntoPair(previous, current, left_pyramid, first, params, params.track_template_px, params.refine_search_px,
                    1, order, n, found, matches, u.tracked);
      narrowed = true;
    }
  }
  // The first pass left too few inliers to trust its motion (a slip far beyond the
  // wheels' prediction, much of the view lost): every other point over the wide window.
  if (!narrowed) {
    u.wide_second_pass = true;
    TrackIntoPair(previous, current, left_pyramid, r1Mr0_predicted, params, params.first_pass_template_px,
                  params.track_search_px, params.track_levels, order, n, found, matches, u.tracked);
  }
  u.matched = static_cast<int>(matches.size());
  const std::vector<int> inliers = EstimateMotion(previous.cams, cams1, matches, r1Mr0_predicted, params, u);
  u.converged = u.failure == VoFailure::kNone;
  if (!u.converged) u.r1Mr0 = r1Mr0_predicted;
  // A failed step still leaves a keyframe (the pair is kept, its points triangulated afresh).
  u.next = u.converged ? NextKeyframe(current, matches, inliers, params) : MakeKeyframe(current, params);
  return u;
}

}  // namespace homing::tracker::vo
