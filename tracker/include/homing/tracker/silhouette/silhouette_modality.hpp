#pragma once
// The "silhouette" modality: the target's outline against a dark background. Each
// correspondence search projects the target's mesh at the pose, follows the outline of
// the projection, places a site every S px on it (its 3D point found by ray casts that
// bisect the outline to 1/32 px) and searches along the outward normal for the image's
// own bright-to-dark step, with a threshold set by the background's noise rather than by
// the edge modality's contrast. So a near-black solar wing against black space, which
// shows no moving edge a contrast threshold fitted on the bus would accept, still pulls
// the pose by its outline, and so does a smooth bus whose limbs are no crease of the mesh.
// It adds residuals only: a frame's loss is judged by the band's edges (its report is
// always enough), and where the background is not dark it samples nothing.
#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "homing/core/camera.hpp"
#include "homing/core/option_table.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/tracker/edge/edge_params.hpp"
#include "homing/tracker/modality.hpp"
#include "homing/tracker/modality_registry.hpp"

namespace homing::tracker::silhouette {

// `tracker.silhouette` in scenario files.
struct SilhouetteParams {
  // The step's threshold (grey levels per px): this many standard deviations of the
  // background's noise, and at least min_contrast.
  double noise_sigmas = 6.0;
  double min_contrast = 2.0;
};

const core::OptionTable<SilhouetteParams>& SilhouetteFields();

struct SilhouetteSite {
  core::Vec3 point_o = core::Vec3::Zero();                    // on the mesh's outline at the pose of the search
  core::Vec2 pixel = core::Vec2::Zero();                      // its projection there
  core::Vec2 normal = core::Vec2::Zero();                     // unit outward normal of the outline
  std::array<double, edge::kMaxEdgeHypotheses> offsets_px{};  // bright-to-dark steps along the normal, strongest first
  int hypothesis_count = 0;
  bool found = false;
  bool observable = true;  // its profile spans the contrast to show the step
};

class SilhouetteModality final : public Modality {
 public:
  // scene: the target's mesh in the object frame (object 0).
  SilhouetteModality(const edge::EdgeTrackerParams& band, const core::Camera& camera, const models::RayScene& scene,
                     SilhouetteParams params);

  std::string_view Name() const override { return "silhouette"; }
  void ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) override;
  // Seed 004 eq. 1 for an outline point: the distance along the outward normal from the
  // projected point to the step nearest it.
  void Linearize(const core::SE3& cMo, Eigen::VectorXd& residuals, PoseJacobian& jacobian) const override;
  const core::MEstimatorParams& Estimator() const override { return band_.estimator; }
  double StandardDeviation() const override { return band_.sigma_px; }
  int CorrespondenceCount() const override;
  void EndFrame(const cv::Mat& /*image*/, const core::SE3& /*cMo*/) override {}
  void Reset() override {}
  ModalityReport Report() const override;

  const std::vector<SilhouetteSite>& sites() const { return sites_; }
  // The outline's sites at cMo (no search): where the mesh's projection meets the background.
  std::vector<SilhouetteSite> SampleOutline(const cv::Size& image_size, const core::SE3& cMo) const;

 private:
  // ... from the mesh's projection at cMo (ProjectMeshMask).
  std::vector<SilhouetteSite> SampleOutline(const cv::Mat& mask, const core::SE3& cMo) const;
  edge::EdgeTrackerParams band_;
  core::Camera camera_;
  const models::RayScene* scene_;
  SilhouetteParams params_;
  std::vector<SilhouetteSite> sites_;
};

ModalityEntry SilhouetteModalityEntry();

}  // namespace homing::tracker::silhouette
