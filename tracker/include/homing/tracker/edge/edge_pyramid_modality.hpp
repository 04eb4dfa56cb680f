#pragma once
// The "edge" modality of the model tracker: one band's moving edges (edge_modality.hpp)
// at full resolution and on the image pyramid the searches use. Beyond its residuals it
// searches for the pose coarse to fine (a PoseSearch: per frame, and from an uncertain
// prior on the first frame), checks a start against the image's edges (a StartCheck,
// oriented_chamfer.hpp, silhouette_check.hpp), and learns its contrasts again after an abrupt illumination
// change (seed 004 IV.C.3).
#include <expected>
#include <memory>
#include <span>
#include <vector>

#include "homing/core/option_table.hpp"
#include "homing/tracker/edge/edge_modality.hpp"
#include "homing/tracker/edge/oriented_chamfer.hpp"
#include "homing/tracker/modality_registry.hpp"
#include "homing/tracker/pose_search.hpp"

namespace homing::tracker::edge {

// The searches' and the start check's fields (`tracker.edge` in scenario files).
struct EdgeSearchParams {
  // The first frame after Initialize starts from a prior that may be a few percent and
  // degrees off (a hand-over from acquisition, a navigation filter): it searches coarse to
  // fine over this many extra pyramid levels, solving all six DOF at each, with this many
  // correspondence searches per level (0 levels: the first frame is tracked as any other).
  int acquisition_pyramid_levels = 2;
  int acquisition_searches = 4;
  // ... from the prior and from eight starts about it, shifted across the line of sight by
  // this percentage of the distance (0: from the prior only).
  double acquisition_offset_pct = 1.5;
  // A start is not taken on trust: until a frame after Initialize passes it, a tracked
  // pose must fit the image, its visible edges within this mean oriented chamfer
  // distance (px) of the image's edges. 0: off.
  double verify_start_max_chamfer_px = 2.5;
  // ... and, with the target's mesh, at least this fraction of the image's bright pixels
  // must lie on the target at the pose (silhouette_check.hpp). 0: off.
  double verify_start_min_explained = 0.98;
};

const core::OptionTable<EdgeSearchParams>& EdgeSearchFields();

class EdgePyramidModality final : public Modality, public PoseSearch, public StartCheck {
 public:
  // coarse_levels: the per-frame search's extra pyramid levels (0: none).
  EdgePyramidModality(const ModelLevel& level, const core::Camera& camera, const models::RayScene* scene,
                      int coarse_levels, EdgeSearchParams search);

  std::string_view Name() const override { return "edge"; }
  void Linearize(const core::SE3& cMo, Eigen::VectorXd& r, PoseJacobian& J) const override {
    full().Linearize(cMo, r, J);
  }
  const core::MEstimatorParams& Estimator() const override { return full().Estimator(); }
  double StandardDeviation() const override { return full().StandardDeviation(); }
  int CorrespondenceCount() const override { return full().CorrespondenceCount(); }

  // The first search of a frame learns the contrasts again when most sites that found an
  // edge last frame find none now.
  void ComputeCorrespondences(const cv::Mat& image, const core::SE3& cMo) override;
  void EndFrame(const cv::Mat& image, const core::SE3& cMo) override;
  void Reset() override;
  ModalityReport Report() const override;

  core::SE3 Search(const cv::Mat& gray, const core::SE3& cMo, SearchStart from) override;
  StartVerdict CheckStart(const cv::Mat& gray, const core::SE3& cMo) const override;
  // The silhouette half alone: the chamfer's edge map costs tens of ms a frame, the
  // silhouette about one (the moving edges already test the edges every frame).
  StartVerdict CheckTracked(const cv::Mat& gray, const core::SE3& cMo) const override;

  // The band's moving edges at full resolution (sites, drawing, visibility).
  const EdgeModality& full() const { return pyramid_.front(); }

 private:
  // Image-plane motion from the coarse pyramid levels.
  core::SE3 SearchCoarse(const cv::Mat& gray, core::SE3 pose);
  // The first frame's wide search from an uncertain prior: coarse to fine, six DOF.
  core::SE3 SearchFromPrior(const cv::Mat& gray, const core::SE3& prior);
  core::SE3 DescendFromPrior(const std::vector<cv::Mat>& pyramid, core::SE3 pose);
  // The start check's silhouette half, into the verdict (a no-op without the mesh).
  void CheckSilhouette(const cv::Mat& gray, const core::SE3& cMo, StartVerdict& verdict) const;

  EdgeTrackerParams params_;
  EdgeSearchParams search_;
  const models::RayScene* scene_;
  int coarse_levels_;
  // pyramid_[p]: the line model searched at pyramid level p (its own contrast memory and
  // face state); p = 0 is full resolution.
  std::vector<EdgeModality> pyramid_;
  struct ChamferKey {
    const void* data = nullptr;
    int rows = 0, cols = 0;
    double sum = 0.0, weighted_sum = 0.0;
    bool operator==(const ChamferKey&) const = default;
  };
  const OrientedChamfer& ChamferOf(const cv::Mat& gray) const;
  mutable std::shared_ptr<OrientedChamfer> chamfer_;  // the last image's edge map
  mutable ChamferKey chamfer_key_;
  double last_found_fraction_ = 0.0;
  bool new_frame_ = true;  // the next ComputeCorrespondences is the frame's first
  bool relearnt_ = false;
};

ModalityEntry EdgeModalityEntry();

// The band's full-resolution moving edges where it has the edge modality, else nullptr.
const EdgeModality* EdgesOf(std::span<const std::unique_ptr<Modality>> modalities);

}  // namespace homing::tracker::edge
