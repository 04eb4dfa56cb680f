#pragma once
// The KLT modality (ViSP's EDGE+KLT hybrid, vpMbKltTracker): corner points detected on the
// model's visible surfaces (Shi-Tomasi), each back-projected onto the model at the pose
// of its detection (a ray cast into the target's mesh gives its object-frame point),
// tracked from frame to frame by OpenCV's pyramidal Lucas-Kanade with the prediction
// as the initial flow, and turned into reprojection residuals (px) for the optimizer.
// Points whose residual stays large after the update are dropped; when too few remain,
// new ones are detected at the refined pose.
#include <expected>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/camera.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/option_table.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/tracker/modality.hpp"
#include "homing/tracker/modality_registry.hpp"

namespace homing::tracker::klt {

struct KltParams {
  int max_points = 300;              // detected at most (goodFeaturesToTrack maxCorners)
  double quality = 0.002;            // Shi-Tomasi quality level (MLI glints set the maximum)
  double min_distance_px = 5.0;      // between detected points
  int window_px = 15;                // Lucas-Kanade window (odd)
  int pyramid_levels = 3;            // Lucas-Kanade pyramid (0: full resolution only)
  int mask_border_px = 5;            // a point this close to the model's silhouette is not kept (ViSP's maskBorder)
  double redetect_fraction = 0.6;    // detect again when fewer than this fraction of the detected points remain
  double max_residual_px = 3.0;      // after the update, a point farther from its projection is dropped
  double forward_backward_px = 1.0;  // a track is dropped if tracking back misses its start by more
  // A point's residual standard deviation, against an edge site's 1 px: the same trust.
  double sigma_px = 1.0;
  // true: back-project the tracked points at every frame's refined pose, so a point's
  // model position never carries an old frame's pose error (against the ground truth of
  // the nominal approach, better than anchoring: tracker/README.md). false (ViSP's
  // design): a point keeps the model point it was detected on until it is dropped.
  bool reproject_every_frame = true;
  core::MEstimatorParams estimator{core::MEstimator::kTukey, 4.6851, 1.345, 2.3849, 0.3};

  std::expected<void, core::InputError> Validate() const;
};

struct KltPoint {
  core::Vec3 point_o;  // on the model, object frame
  core::Vec2 pixel;    // tracked position in the current image
};

class KltModality final : public Modality {
 public:
  // `scene` holds the target's mesh in the object frame (identity pose); it is shared
  // so that a tracker built on a line model's own faces keeps it alive.
  KltModality(KltParams params, core::Camera camera, std::shared_ptr<const models::RayScene> scene);

  std::string_view Name() const override { return "klt"; }
  void ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) override;
  void Linearize(const core::SE3& cMo, Eigen::VectorXd& residuals, PoseJacobian& jacobian) const override;
  const core::MEstimatorParams& Estimator() const override { return params_.estimator; }
  double StandardDeviation() const override { return params_.sigma_px; }
  void EndFrame(const cv::Mat& image, const core::SE3& cMo) override;
  void Reset() override;
  int CorrespondenceCount() const override { return 2 * static_cast<int>(tracked_.size()); }
  // KLT measures the motion since the last frame, not the pose: it never anchors it.
  ModalityReport Report() const override;

  // The points tracked into this frame (their pixels in it).
  const std::vector<KltPoint>& points() const { return tracked_; }
  int detected_count() const { return detected_; }

 private:
  void Detect(const cv::Mat& image8, const core::SE3& cMo);
  // The object-frame point seen through `pixel` at cMo, if the ray hits the mesh (and,
  // with check_border, away from a silhouette: its neighbours mask_border_px away hit the
  // same surface; a tracked point was checked when it was detected).
  std::optional<core::Vec3> BackProject(const core::Vec2& pixel, const core::SE3& oMc, bool check_border) const;

  KltParams params_;
  core::Camera camera_;
  std::shared_ptr<const models::RayScene> scene_;
  std::vector<KltPoint> points_;     // kept at the end of the last frame (pixels in previous_)
  std::vector<KltPoint> tracked_;    // tracked into the current frame
  cv::Mat previous_;                 // last frame, CV_8U
  bool tracked_this_frame_ = false;  // ComputeCorrespondences tracks once per frame
  int detected_ = 0;
};

// The fields of `tracker.klt` in scenario files.
const core::OptionTable<KltParams>& KltFields();

// The registry's "klt" entry: points back-projected onto the scene, or onto the band's own
// .cao faces where there is no mesh.
ModalityEntry KltModalityEntry();

}  // namespace homing::tracker::klt
