#pragma once
// The edge modality: one line model's moving edges as a source of residuals for the
// pose optimizer (tracker/modality.hpp, tracker/pose_optimizer.hpp). Each iteration of correspondences samples
// the visible model edges at the current pose, searches their moving edges and freezes
// the matches; each update iteration linearises the point-to-line distances (seed 004
// eq. 1) about the current pose. Visibility is exact: an occlusion ray against the full
// mesh per site (models::RayScene), after a back-face test for the model's faces.
#include <array>
#include <map>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/camera.hpp"
#include "homing/core/se3.hpp"
#include "homing/models/line_model.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/tracker/edge/edge_params.hpp"
#include "homing/tracker/edge/moving_edge.hpp"
#include "homing/tracker/modality.hpp"

namespace homing::tracker::edge {

struct EdgeSite {
  core::Vec3 point_o = core::Vec3::Zero();  // on the model, object frame
  core::Vec2 pixel = core::Vec2::Zero();    // projection at the pose the search was made from
  core::Vec2 normal = core::Vec2::Zero();   // unit image normal of the projected edge there
  core::Vec2 match = core::Vec2::Zero();    // the moving edge used: the strongest, then the nearest at the pose
  double contrast = 0.0;
  // The candidate edges along the normal, strongest first (offsets from `pixel`).
  std::array<EdgeMatch, kMaxEdgeHypotheses> hypotheses{};
  int hypothesis_count = 0;
  int feature = 0;  // segment index, then circles
  bool found = false;
  bool observable = true;  // its profile has the contrast to show an edge (moving_edge.hpp, Observable)
};

class EdgeModality final : public Modality {
 public:
  // `scene`/`object` give the full mesh for visibility (nullptr: back-face test only).
  EdgeModality(models::LineModel model, EdgeTrackerParams params, core::Camera camera,
               const models::RayScene* scene = nullptr, int object = 0);

  std::string_view Name() const override { return "edge"; }
  // Samples the visible edges at cMo and searches their moving edges in `image` (CV_32F).
  void ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) override;
  // Residuals (px, signed distance of each found site's nearest hypothesis to the
  // projected edge; seed 004 eq. 1) and their Jacobian (camera-frame twist (v, w)).
  void Linearize(const core::SE3& cMo, Eigen::VectorXd& residuals, PoseJacobian& jacobian) const override;
  const core::MEstimatorParams& Estimator() const override { return params_.estimator; }
  double StandardDeviation() const override { return params_.sigma_px; }
  // After the pose update: each site keeps the hypothesis nearest its projection at cMo
  // (as `match`), and each feature remembers the median contrast of those for the next
  // frame's contrast test.
  void EndFrame(const cv::Mat& image, const core::SE3& cMo) override;
  // Forgets the contrasts of previous matches (after a model switch or a re-initialisation).
  void Reset() override {
    feature_contrast_.clear();
    face_visible_.clear();
  }
  int CorrespondenceCount() const override { return found_count(); }
  // Sites sampled and matched; enough when the found fraction reaches min_valid_fraction
  // (seed 004); edges anchor the pose to the model.
  ModalityReport Report() const override;

  // The visible model edges at cMo sampled every step_px (no search): the sites of a
  // frame, or a dense polyline for drawing.
  std::vector<EdgeSite> SampleVisibleEdges(const core::SE3& cMo, double step_px) const;

  const std::vector<EdgeSite>& sites() const { return sites_; }
  int found_count() const;
  int observable_count() const;
  // Found sites of the observable ones: sites without the contrast to show an edge are
  // dropped, not counted as missed (a dark panel against space is not a lost target).
  double FoundFraction() const;
  // Found sites of all sampled: how much of the model a pose explains (a pose search's score).
  double MatchedFraction() const;
  const EdgeTrackerParams& params() const { return params_; }
  const models::LineModel& model() const { return model_; }
  const core::Camera& camera() const { return camera_; }

 private:
  models::LineModel model_;
  EdgeTrackerParams params_;
  core::Camera camera_;
  const models::RayScene* scene_;
  int object_;
  std::vector<EdgeSite> sites_;
  std::map<int, double> feature_contrast_;  // median contrast of each feature's last matches
  // Faces that give edges (the appear/disappear hysteresis); mutable so that drawing
  // (SampleVisibleEdges) reads the state without changing it.
  mutable std::vector<bool> face_visible_;
  std::vector<EdgeSite> Sample(const core::SE3& cMo, double step_px, bool update_face_state) const;
  // The sites along one model edge a-b (projected length_px, the first at first_px, then
  // every step_px) that are in the image and, with a scene, not occluded.
  void AddSites(const core::Vec3& a, const core::Vec3& b, int feature, bool chord, double length_px, double first_px,
                double step_px, const core::SE3& cMo, const core::Vec3& eye_o, std::vector<EdgeSite>& sites) const;
};

}  // namespace homing::tracker::edge
