#include "homing/tracker/edge/edge_tracker.hpp"

#include <fmt/format.h>

#include <cmath>

#include <opencv2/calib3d.hpp>

#include "homing/core/image_pyramid.hpp"
#include "homing/core/so3.hpp"
#include "homing/models/face_mesh.hpp"
#include "homing/tracker/edge/oriented_chamfer.hpp"

namespace homing::tracker::edge {

std::expected<void, std::string> EdgeTrackerConfig::Validate() const {
  if (levels.empty()) return std::unexpected(std::string("levels: at least one line model is needed"));
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (auto ok = levels[i].params.Validate(); !ok)
      return std::unexpected(fmt::format("levels[{}]: {}", i, ok.error()));
    if (!(levels[i].min_distance_m < levels[i].max_distance_m)) {
      return std::unexpected(fmt::format("levels[{}]: min_distance_m must be below max_distance_m", i));
    }
    if (levels[i].model.points.empty()) return std::unexpected(fmt::format("levels[{}]: the line model is empty", i));
    if (!levels[i].modalities.edge && !levels[i].modalities.klt)
      return std::unexpected(fmt::format("levels[{}]: modalities: at least one of edge, klt", i));
    if (auto ok = levels[i].klt.Validate(); levels[i].modalities.klt && !ok)
      return std::unexpected(fmt::format("levels[{}]: klt: {}", i, ok.error()));
  }
  if (!(switch_hysteresis_m >= 0.0)) return std::unexpected(std::string("switch_hysteresis_m must be >= 0"));
  if (!(confident_sigmas >= 0.0 && confident_position_pct > 0.0 && confident_rotation_deg > 0.0))
    return std::unexpected(std::string("confident_sigmas must be >= 0, the bound's percent and degrees > 0"));
  if (correspondence_iterations < 1) return std::unexpected(std::string("correspondence_iterations must be >= 1"));
  if (!(max_residual_px > 0.0)) return std::unexpected(std::string("max_residual_px must be > 0"));
  if (pyramid_levels < 0 || pyramid_levels > 4) {
    return std::unexpected(fmt::format("pyramid_levels must be in [0, 4] (got {})", pyramid_levels));
  }
  if (acquisition_pyramid_levels < 0 || acquisition_pyramid_levels > 4) {
    return std::unexpected(
        fmt::format("acquisition_pyramid_levels must be in [0, 4] (got {})", acquisition_pyramid_levels));
  }
  if (!(acquisition_offset_pct >= 0.0 && acquisition_offset_pct <= 20.0)) {
    return std::unexpected(fmt::format("acquisition_offset_pct must be in [0, 20] (got {})", acquisition_offset_pct));
  }
  if (!(verify_start_max_chamfer_px >= 0.0 && verify_start_max_chamfer_px <= 100.0)) {
    return std::unexpected(
        fmt::format("verify_start_max_chamfer_px must be in [0, 100] (got {})", verify_start_max_chamfer_px));
  }
  if (acquisition_searches < 1 || acquisition_searches > 50) {
    return std::unexpected(fmt::format("acquisition_searches must be in [1, 50] (got {})", acquisition_searches));
  }
  return {};
}

namespace {

// The scene a level's KLT points are back-projected onto: the caller's mesh, or one made
// from the level's own faces (kept alive by the modality).
std::shared_ptr<const models::RayScene> KltScene(const models::RayScene* scene, const models::LineModel& model) {
  if (scene != nullptr) return std::shared_ptr<const models::RayScene>(std::shared_ptr<void>(), scene);
  auto own = models::RayScene::Create();
  if (!own) return nullptr;
  auto mesh = std::make_shared<const models::TriangleMesh>(models::MeshFromFaces(model));
  if (!own->AddObject(mesh, core::SE3())) return nullptr;
  own->Commit();
  return std::make_shared<const models::RayScene>(std::move(*own));
}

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

EdgeTracker::EdgeTracker(EdgeTrackerConfig config, core::Camera camera, const models::RayScene* scene)
    : config_(std::move(config)), camera_(std::move(camera)) {
  // The camera of pyramid level p: x_p = x_0 / 2^p (core/image_pyramid.hpp).
  const int pyramid = std::max(config_.pyramid_levels, config_.acquisition_pyramid_levels);
  for (int p = 0; p <= pyramid; ++p) pyramid_cameras_.push_back(camera_.ScaledImage(1.0 / double(1 << p)));
  for (const ModelLevel& l : config_.levels) {
    modalities_.emplace_back();
    for (int p = 0; p <= pyramid; ++p) {
      // A coarse level samples as densely along the model as full resolution does and
      // keeps the same border in full-resolution pixels; R stays R (the point of it).
      EdgeTrackerParams params = l.params;
      params.sample_step_px = std::max(2.0, l.params.sample_step_px / double(1 << p));
      params.border_px = std::max(2, l.params.border_px >> p);
      modalities_.back().emplace_back(l.model, params, pyramid_cameras_[p], scene, 0);
    }
    klt_.emplace_back();
    if (l.modalities.klt) klt_.back().emplace(l.klt, camera_, KltScene(scene, l.model));
  }
}

const klt::KltModality* EdgeTracker::klt_modality(int level) const {
  const auto& k = klt_.at(level);
  return k ? &*k : nullptr;
}

std::expected<EdgeTracker, std::string> EdgeTracker::Create(EdgeTrackerConfig config, core::Camera camera,
                                                            const models::RayScene* scene) {
  if (auto ok = config.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = camera.Validate(); !ok) return std::unexpected("camera: " + ok.error());
  EdgeTracker tracker(std::move(config), std::move(camera), scene);
  for (std::size_t i = 0; i < tracker.klt_.size(); ++i) {
    if (tracker.config_.levels[i].modalities.klt && !tracker.klt_[i])
      return std::unexpected(fmt::format("levels[{}]: klt: no ray scene for back-projection", i));
  }
  return tracker;
}

void EdgeTracker::Initialize(const core::SE3& cMo, bool verify_start) {
  cMo_ = cMo;
  status_ = core::ClearTrackerStatus();
  initialized_ = true;
  first_frame_ = true;
  verify_start_ = verify_start && config_.verify_start_max_chamfer_px > 0.0;
  forced_level_ = -1;
  have_velocity_ = false;
  velocity_.setZero();
  ResetContrasts();
  level_ = LevelFor(cMo.translation().norm());
}

std::expected<core::SE3, std::string> EdgeTracker::InitializeFromCorrespondences(
    const std::vector<core::Vec3>& points_o, const std::vector<core::Vec2>& pixels, double max_rms_px) {
  if (points_o.size() != pixels.size())
    return std::unexpected(fmt::format("{} object points but {} pixels", points_o.size(), pixels.size()));
  if (points_o.size() < 4)
    return std::unexpected(fmt::format("need at least 4 correspondences (got {})", points_o.size()));
  std::vector<cv::Point3d> object;
  for (std::size_t i = 0; i < points_o.size(); ++i) {
    if (!points_o[i].allFinite() || !pixels[i].allFinite())
      return std::unexpected(fmt::format("correspondence {} is not finite", i));
    object.emplace_back(points_o[i].x(), points_o[i].y(), points_o[i].z());
  }
  // Any camera model: the pixels become rays, and solvePnP sees their normalised
  // coordinates through an identity camera (a central model's rays all start at 0).
  std::vector<cv::Point2d> normalised;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const auto ray = camera_.Unproject(pixels[i]);
    if (!ray || !(ray->direction.z() > 1e-9))
      return std::unexpected(fmt::format("pixel {} has no ray in front of the camera", i));
    normalised.emplace_back(ray->direction.x() / ray->direction.z(), ray->direction.y() / ray->direction.z());
  }
  const cv::Matx33d K = cv::Matx33d::eye();
  const std::vector<double> dist;
  cv::Mat rvec, tvec;
  bool ok = false;
  try {
    ok = cv::solvePnP(object, normalised, K, dist, rvec, tvec, false, cv::SOLVEPNP_SQPNP);
    if (ok) cv::solvePnPRefineLM(object, normalised, K, dist, rvec, tvec);
  } catch (const cv::Exception& e) {
    return std::unexpected(std::string("solvePnP: ") + e.what());
  }
  if (!ok) return std::unexpected(std::string("solvePnP found no pose (degenerate correspondences?)"));
  const core::Vec3 tu(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
  const core::SE3 cMo(core::ExpSO3(tu), core::Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
  double ss = 0.0;
  for (std::size_t i = 0; i < points_o.size(); ++i) {
    const core::Vec3 Xc = cMo * points_o[i];
    if (Xc.z() <= 0.0) return std::unexpected(fmt::format("the solution puts point {} behind the camera", i));
    const auto p = camera_.ProjectPoint(Xc);
    if (!p) return std::unexpected(fmt::format("point {} does not project", i));
    ss += (*p - pixels[i]).squaredNorm();
  }
  const double rms = std::sqrt(ss / points_o.size());
  if (!(rms <= max_rms_px))
    return std::unexpected(fmt::format("reprojection error {:.2f} px rms is above {:.2f} px", rms, max_rms_px));
  Initialize(cMo);
  return cMo;
}

void EdgeTracker::ForceLevel(int level) {
  if (level < 0 || level >= static_cast<int>(modalities_.size())) return;
  forced_level_ = level;
  ResetContrasts();
}

void EdgeTracker::ResetContrasts() {
  for (auto& level : modalities_)
    for (auto& m : level) m.Reset();
  for (auto& k : klt_)
    if (k) k->Reset();
  last_found_fraction_ = 0.0;
}

int EdgeTracker::LevelFor(double d) const {
  for (std::size_t i = 0; i < config_.levels.size(); ++i) {
    if (d >= config_.levels[i].min_distance_m && d < config_.levels[i].max_distance_m) return static_cast<int>(i);
  }
  return 0;
}

bool EdgeTracker::SwitchLevel(double distance_m) {
  const ModelLevel& current = config_.levels[level_];
  int next = level_;
  if (forced_level_ >= 0) {
    next = forced_level_;
  } else if (distance_m < current.min_distance_m - config_.switch_hysteresis_m ||
             distance_m >= current.max_distance_m + config_.switch_hysteresis_m) {
    next = LevelFor(distance_m);
  }
  if (next == level_) return false;
  level_ = next;
  for (auto& m : modalities_[level_]) m.Reset();
  if (klt_[level_]) klt_[level_]->Reset();
  return true;
}

core::SE3 EdgeTracker::SearchCoarse(const cv::Mat& gray, core::SE3 pose) {
  const EdgeTrackerParams& p = config_.levels[level_].params;
  const std::vector<cv::Mat> pyramid = core::BuildPyramid(gray, config_.pyramid_levels + 1, 32);
  for (int l = static_cast<int>(pyramid.size()) - 1; l >= 1; --l) {
    EdgeModality& coarse = modalities_[level_][l];
    coarse.Reset();  // contrasts differ between levels and frames' motion blur
    coarse.ComputeCorrespondences(pyramid[l], pose);
    // Image-plane motion only (v_x, v_y, w_z): what seed 004 Table II's lateral motion
    // needs, and what a small image fixes; depth and out-of-plane rotation are left to
    // full resolution, where a coarse level would only blur them.
    PoseOptimizerOptions options{.max_iterations = p.max_iterations, .convergence_px = p.convergence_px};
    options.free_dof << true, true, false, false, false, true;
    Modality* const one[] = {&coarse};
    const PoseSolution s = OptimizePose(one, pose, options);
    if (s.used_residuals >= 12 && !s.failed && s.cMo.translation().z() > 0.0) pose = s.cMo;
  }
  return pose;
}

core::SE3 EdgeTracker::DescendFromPrior(const std::vector<cv::Mat>& pyramid, core::SE3 pose) {
  const EdgeTrackerParams& p = config_.levels[level_].params;
  const int coarsest = static_cast<int>(pyramid.size()) - 1;
  for (int l = coarsest; l >= 0; --l) {
    EdgeModality& edges = modalities_[level_][l];
    // The coarsest level sees the target smallest: it fixes the image-plane motion only;
    // the scale joins on the levels below, the out-of-plane rotation at full resolution.
    PoseOptimizerOptions options{.max_iterations = p.max_iterations, .convergence_px = p.convergence_px};
    if (l > 0) options.free_dof << true, true, l < coarsest, false, false, true;
    for (int s = 0; s < config_.acquisition_searches; ++s) {
      edges.Reset();  // no contrast memory yet: the prior's sites may sit on other edges
      edges.ComputeCorrespondences(pyramid[l], pose);
      Modality* const one[] = {&edges};
      const PoseSolution sol = OptimizePose(one, pose, options);
      if (sol.used_residuals < 12 || sol.failed || !PlausibleStep(pose, sol.cMo)) break;
      pose = sol.cMo;
    }
    edges.Reset();
  }
  return pose;
}

core::SE3 EdgeTracker::SearchFromPrior(const cv::Mat& gray, const core::SE3& prior) {
  const std::vector<cv::Mat> pyramid = core::BuildPyramid(gray, config_.acquisition_pyramid_levels + 1, 32);
  // Starts: the prior and, on a grid about it across the line of sight, the prior shifted
  // by acquisition_offset_pct of the distance, so an edge one spacing away cannot capture
  // the search. Each descends coarse to fine and is scored by the fraction of sites its
  // pose matches at full resolution (fresh contrasts); a shifted start replaces the
  // prior's descent only when it matches clearly more (a wrong lock matched 0.44-0.63 of
  // the sites where the right pose matched 0.8-0.98; on the singular view, where every
  // pose matches about 0.3, the prior's stands).
  const double step_m = 0.01 * config_.acquisition_offset_pct * prior.translation().norm();
  std::vector<core::Vec3> offsets_m{core::Vec3::Zero()};  // [0]: the prior itself
  for (int dy = -1; step_m > 0.0 && dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx != 0 || dy != 0) offsets_m.emplace_back(dx * step_m, dy * step_m, 0.0);
  EdgeModality& edges = modalities_[level_].front();
  auto descend = [&](const core::Vec3& offset_m, double& found) {
    const core::SE3 pose = DescendFromPrior(pyramid, core::SE3(prior.rotation(), prior.translation() + offset_m));
    edges.Reset();
    edges.ComputeCorrespondences(gray, pose);
    found = edges.FoundFraction();
    return pose;
  };
  double prior_found = 0.0, best_found = -1.0;
  const core::SE3 from_prior = descend(core::Vec3::Zero(), prior_found);
  core::SE3 best = from_prior;
  for (std::size_t i = 1; i < offsets_m.size(); ++i) {
    double found = 0.0;
    const core::SE3 pose = descend(offsets_m[i], found);
    if (found > best_found) best_found = found, best = pose;
  }
  edges.Reset();
  return best_found > prior_found + kShiftedStartMargin ? best : from_prior;
}

PoseSolution EdgeTracker::Refine(const cv::Mat& gray, core::SE3& pose, EdgeTrackResult& out) {
  const ModelLevel& level = config_.levels[level_];
  const EdgeTrackerParams& p = level.params;
  EdgeModality& edges = modalities_[level_].front();
  std::vector<Modality*> active;
  if (level.modalities.edge) active.push_back(&edges);
  if (klt_[level_]) active.push_back(&*klt_[level_]);
  PoseSolution sol;
  for (int c = 0; c < config_.correspondence_iterations; ++c) {
    for (Modality* m : active) m->ComputeCorrespondences(gray, pose);
    // An abrupt illumination change (seed 004 IV.C.3) breaks the contrast test of every
    // site at once: when most sites that found an edge last frame find none now, the
    // contrasts are learnt again from this frame.
    if (level.modalities.edge && c == 0 && last_found_fraction_ > 0.0 &&
        edges.FoundFraction() < std::max(p.min_valid_fraction, 0.5 * last_found_fraction_)) {
      edges.Reset();
      edges.ComputeCorrespondences(gray, pose);
      out.contrasts_relearnt = true;
    }
    sol = OptimizePose(active, pose, {.max_iterations = p.max_iterations, .convergence_px = p.convergence_px});
    pose = sol.cMo;
  }
  for (Modality* m : active) m->EndFrame(gray, pose);
  if (level.modalities.edge) {
    out.sites = static_cast<int>(edges.sites().size());
    out.found = edges.found_count();
    out.found_fraction = edges.FoundFraction();
  }
  if (klt_[level_]) out.klt_points = static_cast<int>(klt_[level_]->points().size());
  return sol;
}

bool EdgeTracker::Found(const PoseSolution& sol, const core::SE3& pose, const EdgeTrackResult& out) const {
  const ModelLevel& level = config_.levels[level_];
  const bool finite = !sol.failed && pose.translation().allFinite() && pose.rotation().allFinite() &&
                      sol.covariance.allFinite() && pose.translation().z() > 0.0;
  // Edges: enough sites matched (seed 004); KLT alone: enough points tracked.
  const bool enough =
      level.modalities.edge ? out.found_fraction >= level.params.min_valid_fraction : out.klt_points >= 6;
  return finite && enough && sol.used_residuals >= 6 && sol.residual_rms <= config_.max_residual_px;
}

bool EdgeTracker::Uncertain(const core::Mat6& covariance, const core::SE3& pose) const {
  if (!(config_.confident_sigmas > 0.0)) return false;
  const double k = config_.confident_sigmas;
  const double position_pct = 100.0 * std::sqrt(covariance.topLeftCorner<3, 3>().trace()) / pose.translation().norm();
  const double rotation_deg = std::sqrt(covariance.bottomRightCorner<3, 3>().trace()) / core::kDeg;
  return !(k * position_pct <= config_.confident_position_pct && k * rotation_deg <= config_.confident_rotation_deg);
}

double EdgeTracker::StartFitPx(const cv::Mat& gray, const core::SE3& pose) const {
  const OrientedChamfer chamfer(gray);
  return chamfer.Score(modalities_[level_].front().SampleVisibleEdges(pose, kStartFitStepPx));
}

EdgeTrackResult EdgeTracker::Track(const cv::Mat& image) {
  EdgeTrackResult out;
  out.cMo = cMo_;
  out.level = level_;
  out.model = config_.levels[level_].name;
  const bool pose_ok =
      initialized_ && cMo_.translation().allFinite() && cMo_.rotation().allFinite() && cMo_.translation().z() > 0.0;
  if (image.empty() || image.channels() != 1 || !pose_ok || status_.state == core::TrackerState::kFailed) {
    status_ = core::UpdateTrackerStatus(status_, false, config_.state);
    out.status = status_;
    return out;
  }
  cv::Mat gray;
  image.convertTo(gray, CV_32F);
  // Distance-based model switching with hysteresis (seed 004 Table I, d_s).
  out.distance_m = cMo_.translation().norm();
  out.switched = SwitchLevel(out.distance_m);
  out.level = level_;
  out.model = config_.levels[level_].name;
  // Constant-velocity prediction from the last two tracked poses.
  core::SE3 pose = config_.constant_velocity && have_velocity_ ? core::SE3::Exp(velocity_) * cMo_ : cMo_;
  // Coarse to fine: one search and update per pyramid level, coarsest first.
  if (first_frame_ && config_.acquisition_pyramid_levels > 0 && config_.levels[level_].modalities.edge) {
    pose = SearchFromPrior(gray, pose);
  } else if (config_.pyramid_levels > 0 && config_.levels[level_].modalities.edge) {
    pose = SearchCoarse(gray, pose);
  }
  first_frame_ = false;
  const PoseSolution sol = Refine(gray, pose, out);
  last_found_fraction_ = out.found_fraction;
  out.residual_rms_px = sol.residual_rms;
  out.iterations = sol.iterations;
  out.target_found = Found(sol, pose, out);
  // The start check; a start that fails it searches wide again next frame from the same prior.
  if (verify_start_ && out.target_found && config_.levels[level_].modalities.edge) {
    out.start_fit_px = StartFitPx(gray, pose);
    out.target_found = out.start_fit_px <= config_.verify_start_max_chamfer_px;
    verify_start_ = !out.target_found;
    first_frame_ = verify_start_;
  }
  status_ = core::UpdateTrackerStatus(status_, out.target_found, config_.state);
  out.status = status_;
  if (out.target_found) {
    velocity_ = (pose * cMo_.Inverse()).Log();
    have_velocity_ = true;
    cMo_ = pose;
    out.covariance = sol.covariance;
    out.uncertain = Uncertain(out.covariance, pose);
  } else {
    have_velocity_ = false;  // no prediction from a lost frame
  }
  out.cMo = cMo_;
  return out;
}

}  // namespace homing::tracker::edge
