#pragma once
// The model-based tracker of seed 004: per frame, choose the line model for the
// camera-target distance (with hysteresis), let the level's modalities (moving edges,
// and optionally KLT points on the model's faces) find their correspondences, refine the
// pose with the one optimizer (robust virtual visual servoing), report its covariance
// and health, and feed core's tracker state machine. Any core::Camera (pinhole, CAHV,
// CAHVOR, CAHVORE). Losing the target is a reported outcome, never an exception.
#include <expected>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/tracker_state.hpp"
#include "homing/tracker/edge/edge_modality.hpp"
#include "homing/tracker/klt/klt_modality.hpp"
#include "homing/tracker/pose_optimizer.hpp"

namespace homing::tracker::edge {

struct EdgeTrackerConfig {
  std::vector<ModelLevel> levels;     // seed 004 Table I: PresetC1 or PresetC2
  double switch_hysteresis_m = 0.02;  // a level is left only this far outside its band
  int correspondence_iterations = 2;  // moving-edge searches per frame, each followed by K updates
  double max_residual_px = 2.5;       // a robust residual above this is a loss
  // Large inter-frame motion (seed 004 Table II): predict each frame's pose from the last
  // two by constant velocity, and search coarse-to-fine on an image pyramid of this many
  // extra levels (each halves the image, so R covers 2^l R full-resolution pixels) before
  // the full-resolution search. Both off by default, as in the seed: on a smooth approach
  // the prediction extrapolates the estimate's own jitter about weakly observed axes
  // (nominal C2: rotation error max 1.19 deg with it, 0.79 without).
  bool constant_velocity = false;
  int pyramid_levels = 0;
  // The first frame after Initialize starts from a prior that may be a few percent and
  // degrees off (a hand-over from acquisition, a navigation filter): it searches coarse to
  // fine over this many extra pyramid levels, solving all six DOF at each, with this many
  // correspondence searches per level (0 levels: the first frame is tracked as any other).
  int acquisition_pyramid_levels = 2;
  int acquisition_searches = 4;
  // ... from the prior and from eight starts about it, shifted across the line of sight by
  // this percentage of the distance (0: from the prior only).
  double acquisition_offset_pct = 1.5;
  // A start is not taken on trust: until a frame after Initialize passes this check, a
  // tracked pose must also fit the image, its visible edges within this mean oriented
  // chamfer distance (px) of the image's edges (tracker/edge/oriented_chamfer.hpp); a
  // wrong lock fails it and the health goes LOST (then FAILED), not NORMAL. 0: off.
  double verify_start_max_chamfer_px = 2.5;
  // Health that vouches for an accuracy: a tracked pose is reported uncertain (tracking
  // goes on; EdgeTrackResult::uncertain) when this many standard deviations of its own
  // covariance exceed the bound, sqrt(tr cov_v) in % of the distance or sqrt(tr cov_w) in
  // degrees. The bound is issue 12's (1 % or 2 deg); 2 sigma is the smallest multiple of
  // 0.25 that leaves no shipped scenario's frame NORMAL while past it (README). 0: off.
  double confident_sigmas = 2.0;
  double confident_position_pct = 1.0;
  double confident_rotation_deg = 2.0;
  core::TrackerStateParams state;

  std::expected<void, std::string> Validate() const;
};

struct EdgeTrackResult {
  core::SE3 cMo;
  core::Mat6 covariance = core::Mat6::Zero();
  bool target_found = false;
  core::TrackerStatus status;
  int level = 0;
  std::string model;
  bool switched = false;
  int sites = 0, found = 0;  // edge sites sampled and matched
  int klt_points = 0;        // KLT points used in the update
  double found_fraction = 0.0;
  double residual_rms_px = 0.0;
  int iterations = 0;
  double distance_m = 0.0;
  bool contrasts_relearnt = false;  // the sites' contrasts were learnt again this frame
  double start_fit_px = -1.0;       // the start check's chamfer distance, where it ran this frame
  bool uncertain = false;           // tracked, but its covariance does not vouch for the bound (confident_sigmas)
};

class EdgeTracker {
 public:
  // scene: the target's full mesh in the object frame (identity pose), for visibility;
  // nullptr uses back-face tests only.
  // A level with KLT points back-projects them onto `scene`, or onto the level's .cao
  // faces when there is none.
  static std::expected<EdgeTracker, std::string> Create(EdgeTrackerConfig config, core::Camera camera,
                                                        const models::RayScene* scene = nullptr);

  // (Re)starts tracking from a known pose; clears LOST/FAILED. verify_start: the pose is
  // checked against the image until a frame passes (verify_start_max_chamfer_px).
  void Initialize(const core::SE3& cMo, bool verify_start = true);
  // (Re)starts from 2D-3D correspondences (object points, their pixels; at least 4),
  // e.g. a user's clicks on model corners or a detector's matches: OpenCV's solvePnP
  // (SQPnP, then Levenberg-Marquardt refinement) on the pixels' rays, so any camera model. Returns
  // the pose, or why none was found (too few points, degenerate, behind the camera,
  // reprojection error above max_rms_px).
  std::expected<core::SE3, std::string> InitializeFromCorrespondences(const std::vector<core::Vec3>& points_o,
                                                                      const std::vector<core::Vec2>& pixels,
                                                                      double max_rms_px = 3.0);
  // Tracks one grey image (CV_8U or CV_32F).
  EdgeTrackResult Track(const cv::Mat& image);
  // An external event (e.g. a sudden illumination change, seed 004 IV.C.3) selects a
  // level by index, held until ReleaseLevel() (or the next Initialize); then the
  // distance decides again.
  void ForceLevel(int level);
  void ReleaseLevel() { forced_level_ = -1; }
  // Forgets the moving edges' expected contrasts (an announced illumination change);
  // the tracker also does this by itself when a frame's sites suddenly stop matching.
  void ResetContrasts();

  const core::SE3& pose() const { return cMo_; }
  int level() const { return level_; }
  const EdgeModality& modality(int level) const { return modalities_.at(level).front(); }
  // The level's KLT modality, or nullptr where the level uses edges only.
  const klt::KltModality* klt_modality(int level) const;
  const core::Camera& camera() const { return camera_; }
  const EdgeTrackerConfig& config() const { return config_; }

 private:
  EdgeTracker(EdgeTrackerConfig config, core::Camera camera, const models::RayScene* scene);
  int LevelFor(double distance_m) const;
  // The level for this frame (distance switch with hysteresis, or the forced one).
  bool SwitchLevel(double distance_m);
  // Coarse-to-fine: image-plane motion from the coarse pyramid levels (edges only).
  core::SE3 SearchCoarse(const cv::Mat& gray, core::SE3 pose);
  // The first frame's wide search from an uncertain prior: coarse to fine, six DOF.
  core::SE3 SearchFromPrior(const cv::Mat& gray, const core::SE3& prior);
  core::SE3 DescendFromPrior(const std::vector<cv::Mat>& pyramid, core::SE3 pose);
  // The full-resolution correspondence and update iterations of the level's modalities.
  PoseSolution Refine(const cv::Mat& gray, core::SE3& pose, EdgeTrackResult& out);
  bool Found(const PoseSolution& sol, const core::SE3& pose, const EdgeTrackResult& out) const;
  // The covariance does not vouch for the accuracy bound (confident_sigmas).
  bool Uncertain(const core::Mat6& covariance, const core::SE3& pose) const;
  // The start check: the level's visible edges at pose against the image's edges.
  double StartFitPx(const cv::Mat& gray, const core::SE3& pose) const;

  EdgeTrackerConfig config_;
  core::Camera camera_;
  // modalities_[level][p]: the level's line model searched at pyramid level p (each with
  // its own contrast memory and face state); p = 0 is full resolution.
  std::vector<std::vector<EdgeModality>> modalities_;
  std::vector<std::optional<klt::KltModality>> klt_;  // per level, where it uses KLT points
  std::vector<core::Camera> pyramid_cameras_;
  core::SE3 cMo_;
  core::Twist velocity_ = core::Twist::Zero();  // last frame's left increment, log(cMo_k cMo_{k-1}^-1)
  bool have_velocity_ = false;
  double last_found_fraction_ = 0.0;
  core::TrackerStatus status_;
  int level_ = 0;
  int forced_level_ = -1;
  bool initialized_ = false;
  bool first_frame_ = false;   // the next Track is the first since Initialize
  bool verify_start_ = false;  // no frame since Initialize has passed the start check yet
};

}  // namespace homing::tracker::edge
