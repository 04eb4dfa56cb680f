#pragma once
// Stereo visual odometry (seed 003 section 2.1; seed 000 section 3, "Estimate Pose"): the
// motion of the rig between two stereo pairs, seeded by wheel odometry and falling back
// to it when it fails.
//
// A keyframe holds the last pair's points with their 3-D positions (interest points
// spread by blocks, features.hpp; stereo, stereo_points.hpp). An update projects each into
// the new left image through the predicted motion, finds it by coarse-to-fine NCC with a
// biquadratic subpixel peak (patch_match.hpp), matches it in the new right image
// along its epipolar curve about the predicted range, and triangulates it again. The
// motion: a RANSAC of 3-point rigid fits (Eigen's Umeyama) scored by reprojection, the
// least-squares fit of its inliers, then the robust maximum-likelihood refinement of all
// four images' reprojections through the one optimizer (stereo_motion_modality.hpp),
// with its covariance. The failure test (too few inliers, a correction of the prediction
// larger than slip can explain, a covariance too wide) hands the step back to the wheels.
#include <cstdint>
#include <expected>
#include <string>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/core/robust_weights.hpp"
#include "homing/core/se3.hpp"
#include "homing/core/types.hpp"
#include "homing/tracker/vo/features.hpp"
#include "homing/tracker/vo/stereo_frame.hpp"
#include "homing/tracker/vo/stereo_points.hpp"

namespace homing::tracker::vo {

struct VoParams {
  FeatureParams features;
  StereoParams stereo;
  // Tracking into the next left image (coarse to fine about the predicted pixel).
  int track_template_px = 15;
  int track_search_px = 97;  // side of the window the template is searched in (+-41 px)
  // The first pass's template: larger, so that a third, quarter-resolution level keeps
  // five pixels of it (the wide search is cheap there) and the wide window stays unambiguous.
  int first_pass_template_px = 21;
  int track_levels = 3;
  int first_pass_points = 48;  // matched over the wide window first (spread over the keyframe)
  // A new point's stereo search about its nearest kept neighbour's range, when one lies
  // within neighbour_px, over neighbour_span_px of disparity.
  double neighbour_px = 80.0, neighbour_span_px = 64.0;
  int refine_search_px = 31;  // the second pass (+-8 px), every other point, about the first pass's motion
  double min_track_score = 0.7;
  // Motion.
  int ransac_iterations = 150;
  double ransac_threshold_px = 2.0;  // a point is an inlier within this in both new images
  std::uint64_t ransac_seed = 1;
  double pixel_sigma_px = 0.3;  // one reprojection residual's standard deviation
  core::MEstimatorParams estimator{core::MEstimator::kTukey, 4.6851, 1.345, 2.3849, 0.2};
  int max_iterations = 10;
  // The failure test (seed 000: the step falls back to wheel odometry).
  int min_inliers = 20;
  double max_correction_m = 0.10;             // plus this fraction of the predicted step
  double max_correction_step_fraction = 1.0;  // (slip never moves the rover farther than commanded)
  double max_correction_deg = 5.0;
  double max_sigma_m = 0.02, max_sigma_deg = 0.5;  // 1 sigma, largest axis

  std::expected<void, core::InputError> Validate() const;
};

// What the next update starts from: one pair's cameras, left image and its 3-D points.
struct VoKeyframe {
  cv::Mat left;
  StereoCameras cams;
  std::vector<StereoPoint> points;
};

// Detects and triangulates the points of a first pair.
VoKeyframe MakeKeyframe(const StereoFrame& frame, const VoParams& params);

enum class VoFailure { kNone, kTooFewPoints, kTooFewInliers, kCorrectionTooLarge, kCovarianceTooWide, kNotConverged };
std::string_view ToString(VoFailure failure);

struct VoUpdate {
  bool converged = false;                      // the motion passed the failure test
  VoFailure failure = VoFailure::kNone;        // why not
  core::SE3 r1Mr0;                             // VO's motion (the prediction where it failed)
  core::Mat6 covariance = core::Mat6::Zero();  // left perturbation of r1Mr0, rig frame 1
  int keyframe_points = 0, tracked = 0, matched = 0, inliers = 0, iterations = 0;
  bool wide_second_pass = false;  // the first pass's motion was not trusted: all points over the wide window
  double residual_rms_px = 0.0;
  VoKeyframe next;  // the new pair's points (inliers kept, blocks topped up)
};

// One VO step from `previous` to `current`, seeded by the wheel-odometry prediction.
VoUpdate UpdateVisualOdometry(const VoKeyframe& previous, const StereoFrame& current, const core::SE3& r1Mr0_predicted,
                              const VoParams& params);

}  // namespace homing::tracker::vo
