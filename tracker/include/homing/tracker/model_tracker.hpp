#pragma once
// The model-based tracker of seed 004: per frame, choose the model band for the
// camera-target distance (with hysteresis), let the band's modalities (built by name from
// the registry: moving edges, KLT points, any registered one) find their
// correspondences, refine the pose with the one optimizer (robust virtual visual
// servoing), judge the frame by the one health policy from what the modalities report,
// and feed core's tracker state machine. It knows no modality's specifics: a modality that
// can search for the pose or check a start offers that as a capability (pose_search.hpp).
// Any core::Camera (pinhole, CAHV, CAHVOR, CAHVORE). Losing the target is a reported
// outcome, never an exception.
#include <expected>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/camera.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/option_table.hpp"
#include "homing/core/tracker_state.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/tracker/health_policy.hpp"
#include "homing/tracker/modality.hpp"
#include "homing/tracker/model_level.hpp"
#include "homing/tracker/pose_optimizer.hpp"

namespace homing::tracker {

struct ModelTrackerConfig {
  std::vector<ModelLevel> levels;     // seed 004 Table I: edge::PresetC1 or edge::PresetC2
  double switch_hysteresis_m = 0.02;  // a band is left only this far outside its distances
  int correspondence_iterations = 2;  // correspondence searches per frame, each followed by K updates
  // Large inter-frame motion (seed 004 Table II): predict each frame's pose from the last
  // two by constant velocity, and let a band's pose search work coarse to fine on an image
  // pyramid of this many extra levels (each halves the image). Both off by default, as in
  // the seed: on a smooth approach the prediction extrapolates the estimate's own jitter
  // about weakly observed axes.
  bool constant_velocity = false;
  int pyramid_levels = 0;
  // FAILED (LOST for max_lost_updates frames) sends the tracker back to acquisition from its
  // last tracked pose: every frame the search from a prior and the start check, until a
  // frame passes (then NORMAL again). Off: FAILED is final, as in seed 001's state machine,
  // until the next Initialize.
  bool reacquire = true;
  // Each modality's fields by its registry name (`tracker.<name>` in scenario files),
  // applied to every band that uses it.
  std::map<std::string, core::OptionValues, std::less<>> modality_options;
  HealthPolicy health;
  core::TrackerStateParams state;

  std::expected<void, core::InputError> Validate() const;
};

struct TrackResult {
  core::SE3 cMo;
  core::SE3 refined_cMo;  // where this frame's search and update went, tracked or not (cMo holds the last tracked)
  core::Mat6 covariance = core::Mat6::Zero();
  bool target_found = false;
  core::TrackerStatus status;
  int level = 0;
  std::string model;
  bool switched = false;
  std::vector<ModalityReport> modalities;  // what each modality of the band found, in band order
  double residual_rms_px = 0.0;
  int iterations = 0;
  double distance_m = 0.0;
  double start_fit_px = -1.0;               // the start check's measure, where it ran this frame (-1: not run)
  double start_explained = -1.0;            // ... its silhouette fraction, or the periodic check's (-1: not measured)
  bool uncertain = false;                   // tracked, but its covariance does not vouch for the health policy's bound
  bool reacquiring = false;                 // FAILED before this frame: it searched from the last tracked pose
  bool reacquired = false;                  // ... and found the target (NORMAL again)
  bool check_failed = false;                // tracked, but the periodic check failed (health_policy.hpp)
  FrameReason reason = FrameReason::kNone;  // why it is not NORMAL

  // The report of the modality of that name, or nullptr where the band has none.
  const ModalityReport* ReportOf(std::string_view name) const;
};

class ModelTracker {
 public:
  // scene: the target's full mesh in the object frame (identity pose), for visibility and
  // back-projection; nullptr uses back-face tests only (and a band's own faces for KLT).
  static std::expected<ModelTracker, std::string> Create(ModelTrackerConfig config, core::Camera camera,
                                                         const models::RayScene* scene = nullptr);

  // (Re)starts tracking from a known pose; clears LOST/FAILED. verify_start: the pose is
  // checked against the image until a frame passes (a band's StartCheck).
  void Initialize(const core::SE3& cMo, bool verify_start = true);
  // (Re)starts from 2D-3D correspondences (object points, their pixels; at least 4),
  // e.g. a user's clicks on model corners or a detector's matches: OpenCV's solvePnP
  // (SQPnP, then Levenberg-Marquardt refinement) on the pixels' rays, so any camera model.
  // Returns the pose, or why none was found (too few points, degenerate, behind the camera,
  // reprojection error above max_rms_px).
  std::expected<core::SE3, std::string> InitializeFromCorrespondences(const std::vector<core::Vec3>& points_o,
                                                                      const std::vector<core::Vec2>& pixels,
                                                                      double max_rms_px = 3.0);
  // Tracks one grey image (CV_8U or CV_32F).
  TrackResult Track(const cv::Mat& image);
  // An external event (e.g. a sudden illumination change, seed 004 IV.C.3) selects a
  // band by index, held until ReleaseLevel() (or the next Initialize); then the
  // distance decides again.
  void ForceLevel(int level);
  void ReleaseLevel() { forced_level_ = -1; }
  // Every modality forgets what it learnt (an announced illumination change).
  void ResetModalities();

  const core::SE3& pose() const { return cMo_; }
  int level() const { return level_; }
  // The band's modalities, in the order its ModelLevel names them.
  std::span<const std::unique_ptr<Modality>> modalities(int level) const { return modalities_.at(level); }
  const core::Camera& camera() const { return camera_; }
  const ModelTrackerConfig& config() const { return config_; }

 private:
  ModelTracker(ModelTrackerConfig config, core::Camera camera);
  int LevelFor(double distance_m) const;
  // The band for this frame (distance switch with hysteresis, or the forced one).
  bool SwitchLevel(double distance_m);
  // The full-resolution correspondence and update iterations of the band's modalities.
  PoseSolution Refine(const cv::Mat& gray, core::SE3& pose, TrackResult& out);
  // The start check on a tracked frame; false where it fails.
  bool PassesStartCheck(const cv::Mat& gray, const core::SE3& pose, TrackResult& out);
  // The periodic check of a tracked pose (HealthPolicy::verify_every_frames): the reason
  // where it failed (the frame then UNCERTAIN, or a loss after too many in a row).
  FrameReason VerifyTracked(const cv::Mat& gray, const core::SE3& pose, TrackResult& out);
  // A pose passed a check: the count to the next starts again.
  void StartChecksAfresh(const core::SE3& checked);
  // The next frame searches from the last tracked pose, as after Initialize.
  void SearchFromLastPose();
  // The state after a frame: the state machine, or re-acquisition's own rule.
  void UpdateStatus(TrackResult& out);

  ModelTrackerConfig config_;
  core::Camera camera_;
  std::vector<std::vector<std::unique_ptr<Modality>>> modalities_;  // [band][modality]
  core::SE3 cMo_;
  core::Twist velocity_ = core::Twist::Zero();  // last frame's left increment, log(cMo_k cMo_{k-1}^-1)
  bool have_velocity_ = false;
  core::TrackerStatus status_;
  int level_ = 0;
  int forced_level_ = -1;
  bool initialized_ = false;
  bool first_frame_ = false;    // the next Track is the first since Initialize
  bool verify_start_ = false;   // no frame since Initialize has passed the start check yet
  core::SE3 last_checked_cMo_;  // the last pose that passed a start or periodic check
  int frames_since_check_ = 0;
  int check_failures_ = 0;  // periodic checks failed in a row
};

}  // namespace homing::tracker
