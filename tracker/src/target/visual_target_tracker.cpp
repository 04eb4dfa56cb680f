#include "homing/tracker/target/visual_target_tracker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>

#include "homing/core/stereo.hpp"
#include "homing/tracker/target/template_warp.hpp"

namespace homing::tracker::target {

std::expected<TemplateWarpMode, std::string> ParseTemplateWarpMode(const std::string& name) {
  if (name == "none") return TemplateWarpMode::kNone;
  if (name == "scale") return TemplateWarpMode::kScale;
  if (name == "scale_roll") return TemplateWarpMode::kScaleRoll;
  return std::unexpected(fmt::format("unknown template warp '{}' (one of: none, scale, scale_roll)", name));
}

std::string_view ToString(TemplateWarpMode mode) {
  switch (mode) {
    case TemplateWarpMode::kNone:
      return "none";
    case TemplateWarpMode::kScale:
      return "scale";
    case TemplateWarpMode::kScaleRoll:
      return "scale_roll";
  }
  return "unknown";
}

VisualTargetTrackerParams ScaledToFocal(VisualTargetTrackerParams p, double focal_px) {
  // Only up: a template needs its seed 001 pixel count for NCC to discriminate, whatever
  // angle it covers (9 px of a 536 px camera matched neighbouring keys of a keyboard).
  const double s = std::max(1.0, focal_px / kSeedNavcamFocalPx);
  if (s < 1.02) return p;  // the seed's navcam (to rounding) or a shorter lens
  const auto odd = [&](int px, int lo, int hi) {
    return std::clamp(2 * int(std::lround(0.5 * (px * s - 1))) + 1, lo, hi);
  };
  p.template_px = odd(p.template_px, 5, 201);
  p.ncc.search_px = std::max(odd(p.ncc.search_px, 7, 2001), p.template_px + 2);
  p.ncc.levels = std::clamp(p.ncc.levels + int(std::lround(std::log2(s))), 1, 6);
  p.stereo.max_disparity_px *= s;
  for (int& t : p.affine.template_sizes_px) t = std::max(4, int(std::lround(t * s)));
  return p;
}

std::expected<void, core::InputError> VisualTargetTrackerParams::Validate() const {
  if (template_px < 5 || template_px % 2 == 0 || template_px > 201) {
    return std::unexpected(
        core::FieldError("template_px", fmt::format("must be odd and in [5, 201] (got {})", template_px)));
  }
  if (ncc.search_px <= template_px || ncc.search_px > 2001) {
    return std::unexpected(
        core::FieldError("search_px", fmt::format("must exceed template_px and be <= 2001 (got {})", ncc.search_px)));
  }
  if (ncc.levels < 1 || ncc.levels > 6)
    return std::unexpected(core::FieldError("levels", fmt::format("must be in [1, 6] (got {})", ncc.levels)));
  if (ncc.candidates < 1 || ncc.refine_px < 1)
    return std::unexpected(core::FieldError("candidates", "and refine_px must be >= 1"));
  if (!(min_ncc_score >= -1.0 && min_ncc_score <= 1.0) || !(min_stereo_score >= -1.0 && min_stereo_score <= 1.0)) {
    return std::unexpected(core::FieldError("min_ncc_score", "and min_stereo_score must be in [-1, 1]"));
  }
  if (!(designation_min_range_m > 0.0 && designation_max_range_m > designation_min_range_m &&
        designation_max_range_m <= 1e5)) {
    return std::unexpected(
        core::FieldError("min_range_m", fmt::format("must be > 0 and below max_range_m (<= 1e5 m) (got {} and {})",
                                                    designation_min_range_m, designation_max_range_m)));
  }
  if (!(max_back_match_px >= 0.0 && max_back_match_px <= 100.0))
    return std::unexpected(core::FieldError("max_back_match_px", "must be in [0, 100] px (0: off)"));
  if (point.state.max_lost_updates < 0) return std::unexpected(core::FieldError("max_lost_updates", "must be >= 0"));
  if (!(ncc.subpixel_sigma_px >= 0.0 && ncc.subpixel_sigma_px <= kMaxSubpixelSigmaPx)) {
    return std::unexpected(core::FieldError(
        "subpixel_sigma_px", fmt::format("must be in [0, {}] (got {})", kMaxSubpixelSigmaPx, ncc.subpixel_sigma_px)));
  }
  return {};
}

namespace {

// The forward-backward check: the loss where the right match's template, searched back
// along its own curve in the left image, lands more than max_back_match_px from left_px.
std::optional<std::string> BackMatchLoss(const StereoStop& stop, const core::Vec2& left_px, const PointStereoMatch& m,
                                         const PointStereoMatchParams& sp, const VisualTargetTrackerParams& params,
                                         std::optional<double> predicted_range_m) {
  if (!(params.max_back_match_px > 0.0)) return std::nullopt;
  const auto back =
      MatchPointStereo(stop.right, stop.left, stop.right_s, stop.left_s, m.right_px, sp, predicted_range_m);
  if (!back) return "stereo forward-backward: " + back.error();
  const double off_px = (back->right_px - left_px).norm();
  if (off_px <= params.max_back_match_px) return std::nullopt;
  return fmt::format("stereo forward-backward: the right match leads back {:.1f} px away (> {:.1f})", off_px,
                     params.max_back_match_px);
}

// A designated point must be in front of both cameras and within the designation's ranges.
std::expected<void, std::string> CheckDesignatedPoint(const StereoStop& stop, const core::Vec3& p_s,
                                                      const VisualTargetTrackerParams& params) {
  const core::Vec3 l = stop.left_s.InCamera(p_s), r = stop.right_s.InCamera(p_s);
  if (!(l.z() > 0.0 && r.z() > 0.0)) return std::unexpected(std::string("the point lies behind a camera"));
  const double range_m = l.norm();
  if (!(range_m >= params.designation_min_range_m && range_m <= params.designation_max_range_m)) {
    return std::unexpected(fmt::format("the point's range {:.3g} m is outside [{:.3g}, {:.3g}] m", range_m,
                                       params.designation_min_range_m, params.designation_max_range_m));
  }
  return {};
}

}  // namespace

VisualTargetTracker::VisualTargetTracker(const VisualTargetTrackerParams& params, const StereoStop& stop,
                                         const core::Vec2& px, const core::Triangulation& fix)
    : params_(params),
      point_(params.point, fix.range_m, fix.point),
      p_s_(fix.point),
      designated_px_(px),
      template_image_(stop.left),
      template_px_(px),
      template_cam_(stop.left_s) {
  if (params.affine_refinement) originals_ = CutOriginalTemplates(stop.left, px, params.affine);
}

std::expected<VisualTargetTracker, std::string> VisualTargetTracker::Designate(
    const StereoStop& stop, const core::Vec2& left_px, const VisualTargetTrackerParams& params) {
  if (auto ok = params.Validate(); !ok) return std::unexpected(ok.error().ToString());
  PointStereoMatchParams sp = params.stereo;
  sp.template_px = params.template_px;
  sp.min_range_m = params.designation_min_range_m, sp.max_range_m = params.designation_max_range_m;
  sp.max_disparity_px = std::numeric_limits<double>::infinity();  // the whole curve between them
  const auto right = MatchPointStereo(stop.left, stop.right, stop.left_s, stop.right_s, left_px, sp);
  if (!right) return std::unexpected("designation: point stereo: " + right.error());
  if (right->score < params.min_stereo_score) {
    return std::unexpected(
        fmt::format("designation: stereo score {:.2f} < {:.2f}", right->score, params.min_stereo_score));
  }
  if (auto loss = BackMatchLoss(stop, left_px, *right, sp, params, std::nullopt))
    return std::unexpected("designation: " + *loss);
  const auto fix =
      core::TriangulatePixels(stop.left_s, left_px, stop.right_s, right->right_px, params.point.pixel_sigma_px);
  if (!fix) return std::unexpected("designation: " + fix.error());
  if (auto ok = CheckDesignatedPoint(stop, fix->point, params); !ok)
    return std::unexpected("designation: " + ok.error());
  return VisualTargetTracker(params, stop, left_px, *fix);
}

std::expected<VisualTargetTracker, std::string> VisualTargetTracker::DesignatePoint(
    const StereoStop& stop, const core::Vec3& p_s, double sigma_m, const VisualTargetTrackerParams& params) {
  if (auto ok = params.Validate(); !ok) return std::unexpected(ok.error().ToString());
  if (!(sigma_m > 0.0)) return std::unexpected(std::string("designation: sigma_m must be > 0"));
  const auto px = stop.left_s.Project(p_s);
  if (!px) return std::unexpected(std::string("designation: the point does not project into the left image"));
  const double half = 0.5 * params.template_px + 2.0;
  if (px->pixel.x() < half || px->pixel.y() < half || px->pixel.x() > stop.left.cols - 1 - half ||
      px->pixel.y() > stop.left.rows - 1 - half) {
    return std::unexpected(std::string("designation: the point's template leaves the left image"));
  }
  if (auto stereo = Designate(stop, px->pixel, params)) return stereo;  // stereo matched there: its fix
  core::Triangulation fix;
  fix.point = p_s, fix.range_m = (p_s - stop.left_s.Center()).norm();
  fix.covariance = sigma_m * sigma_m * core::Mat3::Identity();
  return VisualTargetTracker(params, stop, px->pixel, fix);
}

std::expected<NccMatch, std::string> VisualTargetTracker::Match2d(const StereoStop& stop, const WarpPrediction& w,
                                                                  VisualTargetUpdate& u) const {
  if (params_.warp != TemplateWarpMode::kNone) {
    if (!w) return std::unexpected("template warp: " + w.error());
    u.scale = w->scale;
    if (params_.warp == TemplateWarpMode::kScaleRoll) u.roll_rad = w->roll_rad;
  }
  const cv::Mat templ = WarpTemplate(template_image_, template_px_, u.scale, u.roll_rad, params_.template_px);
  if (templ.empty()) return std::unexpected(std::string("the template leaves its image"));
  auto m = MatchNcc(stop.left, templ, u.predicted_px, params_.ncc);
  if (!m) return std::unexpected("ncc: " + m.error());
  u.ncc_score = m->score;
  if (m->score < params_.min_ncc_score) {  // criterion 1
    return std::unexpected(fmt::format("ncc score {:.2f} < {:.2f}", m->score, params_.min_ncc_score));
  }
  return m;
}

std::pair<core::Vec2, Eigen::Matrix2d> VisualTargetTracker::Refine(const StereoStop& stop, const WarpPrediction& w,
                                                                   VisualTargetUpdate& u) const {
  // The original templates' warp into the last matched image, carried into this one by
  // eqs. 6-10 between those models: the foreshortening an earlier stage found is kept
  // (seed 000's affine tracker follows its parameters from image to image), not
  // rediscovered from the designation's similarity at every stop.
  if (!w) return {u.left_px, original_A_};
  const double c = std::cos(w->roll_rad), s = std::sin(w->roll_rad);
  const Eigen::Matrix2d A0 = w->scale * (Eigen::Matrix2d() << c, -s, s, c).finished() * original_A_;
  const AffineRefinement a = RefineAffine(stop.left, originals_, u.left_px, A0, params_.affine);
  u.affine_stages = a.stages_passed;
  if (a.stages_passed == 0) return {u.left_px, A0};
  return {a.center_px, a.A};
}

VisualTargetUpdate VisualTargetTracker::Update(const StereoStop& stop) {
  VisualTargetUpdate u;
  const auto predicted = stop.left_s.Project(p_s_);
  u.predicted_px = predicted ? predicted->pixel : core::Vec2(-1, -1);
  u.left_px = u.predicted_px;
  auto finish = [&](PointStereoUpdate p) {
    u.target_found = p.target_found;
    u.status = p.status;
    u.loss = p.loss;
    if (p.target_found) p_s_ = p.p_r, u.covariance = p.covariance;
    u.p_s = p_s_;
    u.p_c = stop.left_s.InCamera(p_s_);
    const core::Mat3 R = stop.left_s.Axes();
    u.covariance_c = R * u.covariance * R.transpose();
    u.distance_m = (p_s_ - stop.left_s.Center()).head<2>().norm();
    return u;
  };
  // Seed 000's fault table: NCC fails -> rely on the pose estimate (the 3-D point stands).
  if (!predicted) return finish(point_.Update(std::nullopt, p_s_, "the target does not project"));
  const WarpPrediction w = PredictTemplateWarp(template_cam_, stop.left_s, p_s_);
  const auto m = Match2d(stop, w, u);
  if (!m) return finish(point_.Update(std::nullopt, p_s_, m.error()));
  u.left_px = m->center_px;
  if (params_.affine_refinement) std::tie(u.left_px, original_A_) = Refine(stop, w, u);
  template_image_ = stop.left;  // seed 001 4.3.3: the template is replaced at every update
  template_px_ = u.left_px;
  template_cam_ = stop.left_s;
  PointStereoMatchParams sp = params_.stereo;
  sp.template_px = params_.template_px;
  const double predicted_range_m = (p_s_ - stop.left_s.Center()).norm();
  const auto r = MatchPointStereo(stop.left, stop.right, stop.left_s, stop.right_s, u.left_px, sp, predicted_range_m);
  // No stereo -> keep the previous 3-D point (seed 000); the 2-D track goes on.
  if (!r) return finish(point_.Update(std::nullopt, p_s_, "point stereo: " + r.error()));
  u.right_px = r->right_px;
  u.stereo_score = r->score;
  if (r->score < params_.min_stereo_score) {  // criterion 2
    return finish(point_.Update(std::nullopt, p_s_,
                                fmt::format("stereo score {:.2f} < {:.2f}", r->score, params_.min_stereo_score)));
  }
  if (auto loss = BackMatchLoss(stop, u.left_px, *r, sp, params_, predicted_range_m))
    return finish(point_.Update(std::nullopt, p_s_, *loss));
  return finish(point_.Update(StereoObservation{stop.left_s, stop.right_s, {u.left_px, r->right_px}}, p_s_));
}

}  // namespace homing::tracker::target
