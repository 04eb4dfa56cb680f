#include "homing/tracker/model_tracker.hpp"

#include <fmt/format.h>

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "homing/core/so3.hpp"
#include "homing/tracker/modality_registry.hpp"
#include "homing/tracker/pose_search.hpp"

namespace homing::tracker {

std::expected<void, core::InputError> ModelTrackerConfig::Validate() const {
  if (levels.empty()) return std::unexpected(core::FieldError("levels", "at least one line model is needed"));
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (auto ok = levels[i].params.Validate(); !ok)
      return std::unexpected(core::Within(fmt::format("levels[{}]", i), ok.error()));
    if (!(levels[i].min_distance_m < levels[i].max_distance_m))
      return std::unexpected(
          core::FieldError(fmt::format("levels[{}].min_distance_m", i), "must be below max_distance_m"));
    if (levels[i].model.points.empty())
      return std::unexpected(core::FieldError(fmt::format("levels[{}]", i), "the line model is empty"));
    if (levels[i].modalities.empty())
      return std::unexpected(core::FieldError(fmt::format("levels[{}].modalities", i),
                                              fmt::format("at least one ({})", ModalityRegistry::Global().NameList())));
    for (const std::string& name : levels[i].modalities)
      if (ModalityRegistry::Global().Find(name) == nullptr)
        return std::unexpected(
            core::FieldError(fmt::format("levels[{}].modalities", i),
                             fmt::format("unknown modality '{}' ({})", name, ModalityRegistry::Global().NameList())));
  }
  for (const auto& [name, values] : modality_options)
    if (ModalityRegistry::Global().Find(name) == nullptr)
      return std::unexpected(core::FieldError(
          "modality_options", fmt::format("unknown modality '{}' ({})", name, ModalityRegistry::Global().NameList())));
  if (!(switch_hysteresis_m >= 0.0)) return std::unexpected(core::FieldError("switch_hysteresis_m", "must be >= 0"));
  if (correspondence_iterations < 1)
    return std::unexpected(core::FieldError("correspondence_iterations", "must be >= 1"));
  if (pyramid_levels < 0 || pyramid_levels > 4)
    return std::unexpected(
        core::FieldError("pyramid_levels", fmt::format("must be in [0, 4] (got {})", pyramid_levels)));
  return health.Validate();
}

const ModalityReport* TrackResult::ReportOf(std::string_view name) const {
  for (const ModalityReport& r : modalities)
    if (r.name == name) return &r;
  return nullptr;
}

namespace {

// The one-off costs of a first frame (binding the image libraries' symbols, their thread
// pool and buffers, the scene's first rays) are paid here, before the approach, not in the
// first frame's budget: one frame of a grey image with a bright square, the model 1 m ahead,
// searched, refined and start-checked, then forgotten.
void WarmUp(ModelTracker& tracker) {
  cv::Mat image(tracker.camera().height_px(), tracker.camera().width_px(), CV_8U, cv::Scalar(0));
  cv::rectangle(image, cv::Rect(image.cols / 3, image.rows / 3, image.cols / 3, image.rows / 3), cv::Scalar(200),
                cv::FILLED);
  const core::SE3 ahead(core::Mat3::Identity(), core::Vec3(0.0, 0.0, 1.0));
  cv::Mat gray;
  image.convertTo(gray, CV_32F);
  for (const auto& m : tracker.modalities(0))
    if (const auto* check = dynamic_cast<const StartCheck*>(m.get())) check->CheckStart(gray, ahead);
  tracker.Initialize(ahead);
  tracker.Track(image);
}

}  // namespace

ModelTracker::ModelTracker(ModelTrackerConfig config, core::Camera camera)
    : config_(std::move(config)), camera_(std::move(camera)) {}

std::expected<ModelTracker, std::string> ModelTracker::Create(ModelTrackerConfig config, core::Camera camera,
                                                              const models::RayScene* scene) {
  if (auto ok = config.Validate(); !ok) return std::unexpected(ok.error().ToString());
  if (auto ok = camera.Validate(); !ok) return std::unexpected(core::Within("camera", ok.error()).ToString());
  ModelTracker tracker(std::move(config), std::move(camera));
  static const core::OptionValues kNone;
  for (std::size_t i = 0; i < tracker.config_.levels.size(); ++i) {
    const ModelLevel& level = tracker.config_.levels[i];
    tracker.modalities_.emplace_back();
    for (const std::string& name : level.modalities) {
      const auto options = tracker.config_.modality_options.find(name);
      const ModalityBuild build{level, tracker.camera_, scene, tracker.config_.pyramid_levels,
                                options != tracker.config_.modality_options.end() ? options->second : kNone};
      auto m = ModalityRegistry::Global().Find(name)->make(build);
      if (!m) return std::unexpected(fmt::format("levels[{}]: {}: {}", i, m.error().field, m.error().message));
      tracker.modalities_.back().push_back(std::move(*m));
    }
  }
  WarmUp(tracker);
  tracker.initialized_ = false;  // as created: no pose until Initialize
  tracker.status_ = core::ClearTrackerStatus();
  return tracker;
}

void ModelTracker::Initialize(const core::SE3& cMo, bool verify_start) {
  cMo_ = cMo;
  status_ = core::ClearTrackerStatus();
  initialized_ = true;
  first_frame_ = true;
  verify_start_ = verify_start;
  forced_level_ = -1;
  have_velocity_ = false;
  velocity_.setZero();
  StartChecksAfresh(cMo);
  ResetModalities();
  level_ = LevelFor(cMo.translation().norm());
}

std::expected<core::SE3, std::string> ModelTracker::InitializeFromCorrespondences(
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
    const core::Vec3 p_c = cMo * points_o[i];
    if (p_c.z() <= 0.0) return std::unexpected(fmt::format("the solution puts point {} behind the camera", i));
    const auto p = camera_.ProjectPoint(p_c);
    if (!p) return std::unexpected(fmt::format("point {} does not project", i));
    ss += (*p - pixels[i]).squaredNorm();
  }
  const double rms = std::sqrt(ss / points_o.size());
  if (!(rms <= max_rms_px))
    return std::unexpected(fmt::format("reprojection error {:.2f} px rms is above {:.2f} px", rms, max_rms_px));
  Initialize(cMo);
  return cMo;
}

void ModelTracker::ForceLevel(int level) {
  if (level < 0 || level >= static_cast<int>(modalities_.size())) return;
  forced_level_ = level;
  ResetModalities();
}

void ModelTracker::ResetModalities() {
  for (auto& band : modalities_)
    for (auto& m : band) m->Reset();
}

int ModelTracker::LevelFor(double d) const {
  for (std::size_t i = 0; i < config_.levels.size(); ++i) {
    if (d >= config_.levels[i].min_distance_m && d < config_.levels[i].max_distance_m) return static_cast<int>(i);
  }
  return 0;
}

bool ModelTracker::SwitchLevel(double distance_m) {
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
  for (auto& m : modalities_[level_]) m->Reset();
  return true;
}

PoseSolution ModelTracker::Refine(const cv::Mat& gray, core::SE3& pose, TrackResult& out) {
  const edge::EdgeTrackerParams& p = config_.levels[level_].params;
  std::vector<const ResidualBlock*> blocks;
  for (const auto& m : modalities_[level_]) blocks.push_back(m.get());
  PoseSolution sol;
  for (int c = 0; c < config_.correspondence_iterations; ++c) {
    for (auto& m : modalities_[level_]) m->ComputeCorrespondences(gray, pose);
    sol = OptimizePose(blocks, pose, {.max_iterations = p.max_iterations, .convergence_px = p.convergence_px});
    pose = sol.pose;
  }
  for (auto& m : modalities_[level_]) {
    m->EndFrame(gray, pose);
    out.modalities.push_back(m->Report());
  }
  return sol;
}

bool ModelTracker::PassesStartCheck(const cv::Mat& gray, const core::SE3& pose, TrackResult& out) {
  for (const auto& m : modalities_[level_]) {
    const auto* check = dynamic_cast<const StartCheck*>(m.get());
    if (check == nullptr) continue;
    const StartVerdict verdict = check->CheckStart(gray, pose);
    out.start_fit_px = verdict.score;
    out.start_explained = verdict.explained;
    if (!verdict.passes)
      out.reason = verdict.silhouette_failed ? FrameReason::kStartSilhouette : FrameReason::kStartChamfer;
    // A start that fails searches wide again next frame from the same prior.
    verify_start_ = !verdict.passes;
    first_frame_ = verify_start_;
    return verdict.passes;
  }
  return true;  // no modality of this band checks a start: the check waits for one that does
}

void ModelTracker::StartChecksAfresh(const core::SE3& checked) {
  last_checked_cMo_ = checked;
  check_failures_ = 0;
  frames_since_check_ = 0;
}

FrameReason ModelTracker::VerifyTracked(const cv::Mat& gray, const core::SE3& pose, TrackResult& out) {
  const HealthPolicy& h = config_.health;
  if (h.verify_every_frames <= 0) return FrameReason::kNone;
  ++frames_since_check_;
  if (check_failures_ == 0 && frames_since_check_ < h.verify_every_frames) return FrameReason::kNone;
  for (const auto& m : modalities_[level_]) {
    const auto* check = dynamic_cast<const StartCheck*>(m.get());
    if (check == nullptr) continue;
    frames_since_check_ = 0;
    const StartVerdict verdict = check->CheckTracked(gray, pose);
    out.start_fit_px = verdict.score;
    out.start_explained = verdict.explained;
    if (verdict.passes) {
      StartChecksAfresh(pose);
      return FrameReason::kNone;
    }
    out.check_failed = true;
    if (++check_failures_ >= h.verify_failures_to_reacquire) out.target_found = false;
    return verdict.silhouette_failed ? FrameReason::kCheckSilhouette : FrameReason::kCheckChamfer;
  }
  return FrameReason::kNone;  // no modality of this band checks a pose
}

void ModelTracker::SearchFromLastPose() {
  check_failures_ = 0;
  first_frame_ = true;
  verify_start_ = true;
  have_velocity_ = false;
  ResetModalities();
}

void ModelTracker::UpdateStatus(TrackResult& out) {
  if (out.reacquiring) {
    // Re-acquisition: FAILED until a frame passes the start check, then NORMAL at once
    // (the check vouches for the pose as a new designation would).
    out.reacquired = out.target_found;
    status_ = out.target_found ? core::ClearTrackerStatus() : status_;
    if (!out.target_found) SearchFromLastPose();
  } else if (out.check_failed && !out.target_found) {
    // A lock that failed the periodic check frame after frame is a wrong one: FAILED at
    // once, and the search starts again from the last pose that passed it.
    status_ = core::TrackerStatus{core::TrackerState::kFailed, config_.state.max_lost_updates};
    cMo_ = last_checked_cMo_;
    if (config_.reacquire) SearchFromLastPose();
  } else {
    status_ = core::UpdateTrackerStatus(status_, out.target_found, config_.state);
    if (config_.reacquire && status_.state == core::TrackerState::kFailed) SearchFromLastPose();
  }
  out.status = status_;
}

TrackResult ModelTracker::Track(const cv::Mat& image) {
  TrackResult out;
  out.cMo = out.refined_cMo = cMo_;
  out.level = level_;
  out.model = config_.levels[level_].name;
  const bool pose_ok =
      initialized_ && cMo_.translation().allFinite() && cMo_.rotation().allFinite() && cMo_.translation().z() > 0.0;
  out.reacquiring = config_.reacquire && status_.state == core::TrackerState::kFailed;
  if (image.empty() || image.channels() != 1 || !pose_ok ||
      (status_.state == core::TrackerState::kFailed && !out.reacquiring)) {
    status_ = core::UpdateTrackerStatus(status_, false, config_.state);
    out.status = status_;
    out.reason = FrameReason::kNoImage;
    return out;
  }
  cv::Mat gray;
  image.convertTo(gray, CV_32F);
  // Distance-based model switching with hysteresis (seed 004 Table I, d_s).
  out.distance_m = cMo_.translation().norm();
  out.switched = SwitchLevel(out.distance_m);
  out.level = level_;
  out.model = config_.levels[level_].name;
  // Constant-velocity prediction from the last two tracked poses, then the band's search.
  core::SE3 pose = config_.constant_velocity && have_velocity_ ? core::SE3::Exp(velocity_) * cMo_ : cMo_;
  for (const auto& m : modalities_[level_]) {
    if (auto* search = dynamic_cast<PoseSearch*>(m.get())) {
      pose = search->Search(gray, pose, first_frame_ ? SearchStart::kPrior : SearchStart::kLastFrame);
      break;
    }
  }
  first_frame_ = false;
  const PoseSolution sol = Refine(gray, pose, out);
  out.refined_cMo = pose;
  out.residual_rms_px = sol.residual_rms;
  out.iterations = sol.iterations;
  out.reason = JudgeFrame(config_.health, sol, pose, out.modalities);
  out.target_found = out.reason == FrameReason::kNone;
  FrameReason check = FrameReason::kNone;  // the periodic check's, where it failed
  if (verify_start_ && out.target_found) {
    out.target_found = PassesStartCheck(gray, pose, out);
    if (out.target_found) StartChecksAfresh(pose);
  } else if (out.target_found) {
    check = VerifyTracked(gray, pose, out);
  }
  if (check != FrameReason::kNone) out.reason = check;
  UpdateStatus(out);
  if (out.target_found) {
    velocity_ = (pose * cMo_.Inverse()).Log();
    have_velocity_ = true;
    cMo_ = pose;
    out.covariance = sol.covariance;
    out.uncertain = Uncertain(config_.health, out.covariance, pose, out.modalities);
    if (out.uncertain) out.reason = FrameReason::kUncertain;
    if (check != FrameReason::kNone) out.uncertain = true, out.reason = check;
  } else {
    have_velocity_ = false;  // no prediction from a lost frame
  }
  out.cMo = cMo_;
  return out;
}

}  // namespace homing::tracker
