#pragma once
// The motion between two stereo pairs as a residual block of the one optimizer
// (tracker/pose_optimizer.hpp): its "pose" is r1Mr0 (the rig frame of pair 0 into that of
// pair 1). Each matched point gives eight reprojection residuals (seed 003 section 2.1,
// step 3, the maximum-likelihood stage): its pair-0 position moved into pair 1 against
// its pixels in both pair-1 images, and its pair-1 position moved back against its pixels
// in both pair-0 images, so both triangulations are held to what both pairs saw.
#include <vector>

#include "homing/core/placed_camera.hpp"
#include "homing/tracker/residual_block.hpp"
#include "homing/tracker/vo/stereo_points.hpp"

namespace homing::tracker::vo {

struct MotionMatch {
  StereoPoint in0, in1;  // the same scene point in pair 0 and pair 1
};

class StereoMotionModality final : public ResidualBlock {
 public:
  StereoMotionModality(StereoCameras cams0, StereoCameras cams1, std::vector<MotionMatch> matches, double sigma_px,
                       core::MEstimatorParams estimator)
      : cams0_(std::move(cams0)),
        cams1_(std::move(cams1)),
        matches_(std::move(matches)),
        sigma_px_(sigma_px),
        estimator_(estimator) {}

  std::string_view Name() const override { return "stereo_motion"; }
  // Rows 8i..8i+7: (x, y) in left 1, right 1, left 0, right 0; Jacobian for r1Mr0'
  // = exp(delta) r1Mr0.
  void Linearize(const core::SE3& r1Mr0, Eigen::VectorXd& residuals, PoseJacobian& jacobian) const override;
  const core::MEstimatorParams& Estimator() const override { return estimator_; }
  double StandardDeviation() const override { return sigma_px_; }
  int CorrespondenceCount() const override { return 8 * static_cast<int>(matches_.size()); }

 private:
  StereoCameras cams0_, cams1_;
  std::vector<MotionMatch> matches_;
  double sigma_px_;
  core::MEstimatorParams estimator_;
};

}  // namespace homing::tracker::vo
