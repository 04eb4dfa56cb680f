#include "homing/tracker/edge/edge_pyramid_modality.hpp"

#include <algorithm>
#include <cmath>

#include "homing/core/image_pyramid.hpp"
#include "homing/core/so3.hpp"
#include "homing/tracker/edge/moving_edge.hpp"
#include "homing/tracker/edge/oriented_chamfer.hpp"
#include "homing/tracker/edge/silhouette_check.hpp"
#include "homing/tracker/pose_optimizer.hpp"

namespace homing::tracker::edge {
namespace {

// How much larger a fraction of found sites a shifted start needs to replace the prior's.
constexpr double kShiftedStartMargin = 0.1;
constexpr double kStartFitStepPx = 4.0;  // site spacing of the start check

// A search step from an uncertain prior moves the target by at most a fifth of its
// distance and 15 deg: a larger one is a divergence on too few or wrong edges.
bool PlausibleStep(const core::SE3& from, const core::SE3& to) {
  const double d = from.translation().norm();
  const double angle_rad = core::LogSO3(to.rotation() * from.rotation().transpose()).norm();
  return to.translation().z() > 0.0 && (to.translation() - from.translation()).norm() < 0.2 * d &&
         angle_rad < 15.0 * M_PI / 180.0;
}

}  // namespace

const core::OptionTable<EdgeSearchParams>& EdgeSearchFields() {
  static const core::OptionTable<EdgeSearchParams> table = [] {
    core::OptionTable<EdgeSearchParams> t;
    t.Integer("acquisition_pyramid_levels", &EdgeSearchParams::acquisition_pyramid_levels, 0, 4, "levels",
              "extra pyramid levels of the first frame's search from a prior");
    t.Integer("acquisition_searches", &EdgeSearchParams::acquisition_searches, 1, 50, "searches",
              "correspondence searches per level of that search");
    t.Real("acquisition_offset_pct", &EdgeSearchParams::acquisition_offset_pct, 0.0, 20.0, "%",
           "the eight shifted starts' offset across the line of sight, % of the distance");
    t.Real("verify_start_max_chamfer_px", &EdgeSearchParams::verify_start_max_chamfer_px, 0.0, 100.0, "px",
           "a start's visible edges must lie within this mean oriented chamfer distance (0: no check)");
    t.Real("verify_start_min_explained", &EdgeSearchParams::verify_start_min_explained, 0.0, 1.0, "",
           "a start must put at least this fraction of the image's bright pixels on the target (0: no check)");
    return t;
  }();
  return table;
}

EdgePyramidModality::EdgePyramidModality(const ModelLevel& level, const core::Camera& camera,
                                         const models::RayScene* scene, int coarse_levels, EdgeSearchParams search)
    : params_(level.params), search_(search), scene_(scene), coarse_levels_(coarse_levels) {
  const int levels = std::max(coarse_levels, search.acquisition_pyramid_levels);
  for (int p = 0; p <= levels; ++p) {
    // The camera of pyramid level p: x_p = x_0 / 2^p (core/image_pyramid.hpp). A coarse
    // level samples as densely along the model as full resolution does and keeps the same
    // border in full-resolution pixels; R stays R (the point of it).
    EdgeTrackerParams params = level.params;
    params.sample_step_px = std::max(2.0, level.params.sample_step_px / double(1 << p));
    params.border_px = std::max(2, level.params.border_px >> p);
    pyramid_.emplace_back(level.model, params, camera.ScaledImage(1.0 / double(1 << p)), scene, 0);
  }
}

void EdgePyramidModality::ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) {
  EdgeModality& edges = pyramid_.front();
  if (new_frame_) relearnt_ = false;
  edges.ComputeCorrespondences(image, cMo);
  // An abrupt illumination change (seed 004 IV.C.3) breaks the contrast test of every
  // site at once: when most sites that found an edge last frame find none now, the
  // contrasts are learnt again from this frame.
  if (new_frame_ && last_found_fraction_ > 0.0 &&
      edges.FoundFraction() < std::max(params_.min_valid_fraction, 0.5 * last_found_fraction_)) {
    edges.Reset();
    edges.ComputeCorrespondences(image, cMo);
    relearnt_ = true;
  }
  new_frame_ = false;
}

void EdgePyramidModality::EndFrame(const cv::Mat& image, const core::SE3& cMo) {
  pyramid_.front().EndFrame(image, cMo);
  last_found_fraction_ = pyramid_.front().FoundFraction();
  new_frame_ = true;
}

void EdgePyramidModality::Reset() {
  for (EdgeModality& m : pyramid_) m.Reset();
  last_found_fraction_ = 0.0;
  new_frame_ = true;
}

ModalityReport EdgePyramidModality::Report() const {
  ModalityReport r = full().Report();
  r.relearnt = relearnt_;
  return r;
}

core::SE3 EdgePyramidModality::Search(const cv::Mat& gray, const core::SE3& cMo, SearchStart from) {
  if (from == SearchStart::kPrior && search_.acquisition_pyramid_levels > 0) return SearchFromPrior(gray, cMo);
  if (coarse_levels_ > 0) return SearchCoarse(gray, cMo);
  return cMo;
}

// The image's edge map is the start check's cost: a frame that checks twice (the prior's
// descent, then the tracked pose) builds it once. The key is the image's buffer and two
// sums over all its pixels (plain and row-weighted), so a new frame in a reused buffer is
// not taken for the last one: a sample of pixels is all black in most frames of space.
const OrientedChamfer& EdgePyramidModality::ChamferOf(const cv::Mat& gray) const {
  double sum = 0.0, weighted = 0.0;
  for (int y = 0; y < gray.rows; ++y) {
    const float* row = gray.ptr<float>(y);
    double row_sum = 0.0;
    for (int x = 0; x < gray.cols; ++x) row_sum += row[x] * (1.0 + 1e-3 * x);
    sum += row_sum, weighted += row_sum * (y + 1);
  }
  const ChamferKey key{gray.data, gray.rows, gray.cols, sum, weighted};
  if (!chamfer_ || !(chamfer_key_ == key)) {
    if (chamfer_ && chamfer_.use_count() == 1) {
      chamfer_->Rebuild(gray);  // in the last one's buffers (a copy of the modality shares it: a new one then)
    } else {
      chamfer_ = std::make_shared<OrientedChamfer>(gray);
    }
    chamfer_key_ = key;
  }
  return *chamfer_;
}

StartVerdict EdgePyramidModality::CheckStart(const cv::Mat& gray, const core::SE3& cMo) const {
  StartVerdict verdict;
  if (search_.verify_start_max_chamfer_px > 0.0) {
    const OrientedChamfer& chamfer = ChamferOf(gray);
    // Scored on the edges the image can show: a dark panel's outline against space has no
    // image edge at the true pose either (moving_edge.hpp, Observable).
    std::vector<EdgeSite> sites = pyramid_.front().SampleVisibleEdges(cMo, kStartFitStepPx);
    std::erase_if(sites, [&](const EdgeSite& s) {
      return !Observable(SearchEdgeProfile(gray, s.pixel, s.normal, params_.search_range_px, 0.0, params_, 1), params_);
    });
    verdict.score = chamfer.Score(OrientedChamfer::Prepare(sites));
    verdict.passes = verdict.score <= search_.verify_start_max_chamfer_px;
  }
  const bool edges_pass = verdict.passes;
  CheckSilhouette(gray, cMo, verdict);
  // It failed on the silhouette only where the edges passed; either failure fails it.
  verdict.silhouette_failed = edges_pass && verdict.silhouette_failed;
  verdict.passes = edges_pass && verdict.passes;
  return verdict;
}

StartVerdict EdgePyramidModality::CheckTracked(const cv::Mat& gray, const core::SE3& cMo) const {
  StartVerdict verdict;
  CheckSilhouette(gray, cMo, verdict);
  return verdict;
}

void EdgePyramidModality::CheckSilhouette(const cv::Mat& gray, const core::SE3& cMo, StartVerdict& verdict) const {
  if (scene_ == nullptr || !(search_.verify_start_min_explained > 0.0)) return;
  // Bright: able to show an edge against the black level (moving_edge.hpp, Observable).
  const auto fit = FitSilhouette(gray, full().camera(), scene_->mesh(0), cMo, 2.0 * params_.min_contrast);
  if (!fit) return;
  verdict.explained = fit->explained;
  verdict.silhouette_failed = fit->explained < search_.verify_start_min_explained;
  verdict.passes = !verdict.silhouette_failed;
}

core::SE3 EdgePyramidModality::SearchCoarse(const cv::Mat& gray, core::SE3 pose) {
  const std::vector<cv::Mat> pyramid = core::BuildPyramid(gray, coarse_levels_ + 1, 32);
  for (int l = static_cast<int>(pyramid.size()) - 1; l >= 1; --l) {
    EdgeModality& coarse = pyramid_[l];
    coarse.Reset();  // contrasts differ between levels and frames' motion blur
    coarse.ComputeCorrespondences(pyramid[l], pose);
    // Image-plane motion only (v_x, v_y, w_z): what seed 004 Table II's lateral motion
    // needs, and what a small image fixes; depth and out-of-plane rotation are left to
    // full resolution, where a coarse level would only blur them.
    PoseOptimizerOptions options{.max_iterations = params_.max_iterations, .convergence_px = params_.convergence_px};
    options.free_dof << true, true, false, false, false, true;
    const ResidualBlock* const one[] = {&coarse};
    const PoseSolution s = OptimizePose(one, pose, options);
    if (s.used_residuals >= 12 && !s.failed && s.pose.translation().z() > 0.0) pose = s.pose;
  }
  return pose;
}

core::SE3 EdgePyramidModality::DescendFromPrior(const std::vector<cv::Mat>& pyramid, core::SE3 pose) {
  const int coarsest = static_cast<int>(pyramid.size()) - 1;
  for (int l = coarsest; l >= 0; --l) {
    EdgeModality& edges = pyramid_[l];
    // The coarsest level sees the target smallest: it fixes the image-plane motion only;
    // the scale joins on the levels below, the out-of-plane rotation at full resolution.
    PoseOptimizerOptions options{.max_iterations = params_.max_iterations, .convergence_px = params_.convergence_px};
    if (l > 0) options.free_dof << true, true, l < coarsest, false, false, true;
    for (int s = 0; s < search_.acquisition_searches; ++s) {
      edges.Reset();  // no contrast memory yet: the prior's sites may sit on other edges
      edges.ComputeCorrespondences(pyramid[l], pose);
      const ResidualBlock* const one[] = {&edges};
      const PoseSolution sol = OptimizePose(one, pose, options);
      if (sol.used_residuals < 12 || sol.failed || !PlausibleStep(pose, sol.pose)) break;
      pose = sol.pose;
    }
    edges.Reset();
  }
  return pose;
}

core::SE3 EdgePyramidModality::SearchFromPrior(const cv::Mat& gray, const core::SE3& prior) {
  const std::vector<cv::Mat> pyramid = core::BuildPyramid(gray, search_.acquisition_pyramid_levels + 1, 32);
  // Starts: the prior and, on a grid about it across the line of sight, the prior shifted
  // by acquisition_offset_pct of the distance, so an edge one spacing away cannot capture
  // the search. Each descends coarse to fine and is scored by the fraction of sites its
  // pose matches at full resolution (fresh contrasts); a shifted start replaces the
  // prior's descent only when it matches clearly more (a wrong lock matches far fewer
  // sites than the right pose; on a singular view every pose matches about as many, and
  // the prior's stands).
  const double step_m = 0.01 * search_.acquisition_offset_pct * prior.translation().norm();
  std::vector<core::Vec3> offsets_m{core::Vec3::Zero()};  // [0]: the prior itself
  for (int dy = -1; step_m > 0.0 && dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx != 0 || dy != 0) offsets_m.emplace_back(dx * step_m, dy * step_m, 0.0);
  EdgeModality& edges = pyramid_.front();
  auto descend = [&](const std::vector<cv::Mat>& levels, const core::Vec3& offset_m, double& found) {
    const core::SE3 pose = DescendFromPrior(levels, core::SE3(prior.rotation(), prior.translation() + offset_m));
    edges.Reset();
    edges.ComputeCorrespondences(gray, pose);
    found = edges.MatchedFraction();
    return pose;
  };
  double prior_found = 0.0, best_found = -1.0;
  const core::SE3 from_prior = descend(pyramid, core::Vec3::Zero(), prior_found);
  // The prior's own descent that passes the start check needs no other start: the others
  // are there to escape a capture the check would reject (and cost nine descents). First
  // the prior refined at full resolution alone: a coarse level can blur a repeated
  // structure (a wing's panels) into a shift that the finer levels then keep.
  const bool checks = search_.verify_start_max_chamfer_px > 0.0 || search_.verify_start_min_explained > 0.0;
  if (checks) {
    double fine_found = 0.0;
    for (const bool coarse : {true, false}) {
      const core::SE3 pose = coarse ? from_prior : descend({pyramid.front()}, core::Vec3::Zero(), fine_found);
      if (CheckStart(gray, pose).passes) {
        edges.Reset();
        return pose;
      }
    }
  }
  // Else the shifted starts; one that passes the check is preferred to any that does not
  // (the check is what the tracker's state will rest on), then the most sites matched.
  core::SE3 best = from_prior;
  bool best_passes = false;
  for (std::size_t i = 1; i < offsets_m.size(); ++i) {
    double found = 0.0;
    const core::SE3 pose = descend(pyramid, offsets_m[i], found);
    const bool passes = checks && CheckStart(gray, pose).passes;
    if (passes > best_passes || (passes == best_passes && found > best_found))
      best_found = found, best = pose, best_passes = passes;
  }
  edges.Reset();
  if (best_passes) return best;
  return best_found > prior_found + kShiftedStartMargin ? best : from_prior;
}

ModalityEntry EdgeModalityEntry() {
  ModalityEntry e;
  e.name = "edge";
  e.summary = "moving edges of the band's line model (seed 004 eq. 1), coarse-to-fine search, start check";
  e.fields = EdgeSearchFields().Fields();
  e.make = [](const ModalityBuild& b) -> std::expected<std::unique_ptr<Modality>, core::InputError> {
    auto search = EdgeSearchFields().Apply(b.options, {}, "edge.");
    if (!search) return std::unexpected(search.error());
    return std::make_unique<EdgePyramidModality>(b.level, b.camera, b.scene, b.search_pyramid_levels, *search);
  };
  return e;
}

const EdgeModality* EdgesOf(std::span<const std::unique_ptr<Modality>> modalities) {
  for (const auto& m : modalities)
    if (const auto* edges = dynamic_cast<const EdgePyramidModality*>(m.get())) return &edges->full();
  return nullptr;
}

}  // namespace homing::tracker::edge
