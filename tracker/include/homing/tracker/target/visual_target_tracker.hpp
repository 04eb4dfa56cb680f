#pragma once
// The flown visual target tracker of MER (seed 001 section 4, Fig. 2) at one stop:
// predict the target's pixel from its 3D estimate and the stop's camera models (the
// pose estimate is in them), scale and roll the previous template (eqs. 6-10), find it
// by coarse-to-fine NCC in the search window, replace the template, point stereo along
// the epipolar curve, and update the target's 3D position, with the four loss criteria
// and the LOST/FAILED state machine (4.6). The configurations the seeds compare differ
// in the template warp: none (pure NCC), scale, scale and roll (flown); the FDD design
// (seed 000 5.4) and homing's best add the affine refinement against the original
// templates after NCC.
#include <expected>
#include <string>

#include <opencv2/core.hpp>

#include "homing/core/input_error.hpp"
#include "homing/core/placed_camera.hpp"
#include "homing/tracker/target/affine_refiner.hpp"
#include "homing/tracker/target/ncc.hpp"
#include "homing/tracker/target/point_stereo_match.hpp"
#include "homing/tracker/target/point_stereo_tracker.hpp"
#include "homing/tracker/target/template_warp.hpp"

namespace homing::tracker::target {

enum class TemplateWarpMode { kNone, kScale, kScaleRoll };
std::expected<TemplateWarpMode, std::string> ParseTemplateWarpMode(const std::string& name);
std::string_view ToString(TemplateWarpMode mode);

struct VisualTargetTrackerParams {
  TemplateWarpMode warp = TemplateWarpMode::kScaleRoll;
  int template_px = 21;  // seed 001 5: 21x21 best on natural rock
  NccParams ncc;         // 161x161 search
  PointStereoMatchParams stereo;
  // Designation searches the whole epipolar curve between these ranges (from the left
  // camera), and a designated point outside them, or behind either camera, is refused.
  double designation_min_range_m = 1.0;
  double designation_max_range_m = 100.0;
  double min_ncc_score = 0.7;     // loss criterion 1
  double min_stereo_score = 0.7;  // loss criterion 2
  // The forward-backward check of point stereo: the right match's template, searched back
  // along its own epipolar curve in the left image, must land within this of the left
  // pixel, else the match is refused (a confident match of the wrong place). 0: off.
  double max_back_match_px = 2.0;
  PointStereoParams point;         // criteria 3 and 4, the state machine
  bool affine_refinement = false;  // seed 000's second stage
  AffineRefinerParams affine;

  std::expected<void, core::InputError> Validate() const;
};

// The focal length of seed 001's navcam (6 mm, 4.65 um pixels), which its pixel sizes
// (21 px template, 161 px search, 3 levels, 80 px of disparity) are for.
inline constexpr double kSeedNavcamFocalPx = 0.006 / 4.65e-6;
// The same tracker for a camera of focal length focal_px: for a longer focal length the
// template, the search window, the stereo span and the affine templates scaled by
// focal_px / kSeedNavcamFocalPx (odd sizes), one pyramid level more per doubling, so that
// they cover the same angles. Never down: the seed's sizes are the smallest (the navcam, and
// a shorter lens, keep them).
VisualTargetTrackerParams ScaledToFocal(VisualTargetTrackerParams params, double focal_px);

// One stop's stereo pair, grey CV_32F, and its camera models (any of core's: CAHV,
// CAHVOR, CAHVORE, pinhole with OpenCV distortion) placed in the site frame as the pose
// estimate places them.
struct StereoStop {
  cv::Mat left, right;
  core::PlacedCamera left_s, right_s;
};

struct VisualTargetUpdate {
  bool target_found = false;
  core::TrackerStatus status;
  core::Vec2 predicted_px = core::Vec2::Zero();  // where the pose estimate put the target
  core::Vec2 left_px = core::Vec2::Zero();       // tracked (the prediction when NCC failed)
  core::Vec2 right_px = core::Vec2::Zero();
  core::Vec3 p_s = core::Vec3::Zero();  // the target's estimate after this update
  // The same in this stop's left camera frame (x along H', y along V', z along A): what
  // an arm or the goal needs, free of the pose estimate's drift.
  core::Vec3 p_c = core::Vec3::Zero();
  core::Mat3 covariance_c = core::Mat3::Zero();
  core::Mat3 covariance = core::Mat3::Zero();
  double ncc_score = -1.0, stereo_score = -1.0;
  double scale = 1.0, roll_rad = 0.0;  // the template warp applied
  int affine_stages = 0;               // refinement stages that passed (0: the NCC point)
  double distance_m = 0.0;             // horizontal distance from the left camera
  std::string loss;                    // the criterion that fired ("" when found)
};

class VisualTargetTracker {
 public:
  // Designation from a 2-D pixel in the left image (seed 001 section 3, way 1): the
  // first 3-D position by point stereo.
  static std::expected<VisualTargetTracker, std::string> Designate(const StereoStop& stop, const core::Vec2& left_px,
                                                                   const VisualTargetTrackerParams& params);
  // Designation from a 3-D point (seed 001 section 3, ways 2-4): p_s in this stop's site
  // frame (a point from an earlier stereo map, or a rover-frame point already placed by
  // the pose estimate: rMs * p_r), known to sigma_m. The template is cut where p_s
  // projects in the left image; point stereo there refines the 3-D position when it
  // matches (score >= the criterion-2 minimum), else the given point stands.
  static std::expected<VisualTargetTracker, std::string> DesignatePoint(const StereoStop& stop, const core::Vec3& p_s,
                                                                        double sigma_m,
                                                                        const VisualTargetTrackerParams& params);
  VisualTargetUpdate Update(const StereoStop& stop);
  // The rover drove commanded_m (odometry) since the last update: the tolerances grow.
  void Drove(double commanded_m) { point_.Drove(commanded_m); }

  const core::Vec3& target_s() const { return p_s_; }
  const core::Vec2& designated_px() const { return designated_px_; }
  const VisualTargetTrackerParams& params() const { return params_; }
  const core::TrackerStatus& status() const { return point_.status(); }

 private:
  VisualTargetTracker(const VisualTargetTrackerParams& params, const StereoStop& stop, const core::Vec2& px,
                      const core::Triangulation& fix);
  using WarpPrediction = std::expected<TemplateWarpPrediction, std::string>;
  // The 2-D stage: warp the template by the predicted scale and roll (eqs. 6-10 from the
  // template's camera to this stop's) and match it; the match or the loss reason.
  std::expected<NccMatch, std::string> Match2d(const StereoStop& stop, const WarpPrediction& w,
                                               VisualTargetUpdate& u) const;
  // The affine stage from the NCC point u.left_px: the refined point (or the NCC one)
  // and the warp of the original templates into this image (refined, or predicted).
  std::pair<core::Vec2, Eigen::Matrix2d> Refine(const StereoStop& stop, const WarpPrediction& w,
                                                VisualTargetUpdate& u) const;

  VisualTargetTrackerParams params_;
  PointStereoTracker point_;
  core::Vec3 p_s_;
  core::Vec2 designated_px_;
  // The template's source: the last image where the target was matched, its pixel, and
  // that stop's left model (for eqs. 6-10).
  cv::Mat template_image_;
  core::Vec2 template_px_;
  core::PlacedCamera template_cam_;
  // The designation's fixed templates and their affine warp into the template's source
  // image (the last refined one, carried forward by eqs. 6-10 between stops), for the
  // affine refinement.
  OriginalTemplates originals_;
  Eigen::Matrix2d original_A_ = Eigen::Matrix2d::Identity();
};

}  // namespace homing::tracker::target
