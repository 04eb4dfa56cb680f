#pragma once
// Feature-based stereo (seed 003 section 2.1, step 2): a left-image point's right match
// searched along its epipolar curve (tracker/target/point_stereo_match.hpp, subpixel),
// then its 3-D position in the rig frame by intersecting the two rays through the camera
// models (the motion's maximum likelihood weighs the pixels, not these points, so no
// point covariance is carried).
#include <expected>
#include <optional>
#include <string>

#include "homing/core/input_error.hpp"
#include "homing/core/types.hpp"
#include "homing/tracker/target/point_stereo_match.hpp"
#include "homing/tracker/vo/stereo_frame.hpp"

namespace homing::tracker::vo {

struct StereoParams {
  // A full search (no predicted range) spans max_disparity_px from infinity; a predicted
  // one (a point tracked from the last pair) spans predicted_span_px about it. Only the
  // coarse pass's best sample is searched about in full (VO's RANSAC drops the rare
  // wrong peak; the target tracker keeps three).
  // A 19 px template (bench vo's five traverses, 1024x768 mean drift with the full coarse
  // pass: 11 px 0.078 %, 15 px 0.048 %, 19 px 0.034 %, 21 px 0.039 %); the coarse pass on
  // the curve (the pair is calibrated; 13-18 % less time per update, drift 0.043 %).
  target::PointStereoMatchParams match{.template_px = 19,
                                       .vertical_tolerance_px = 1,
                                       .max_disparity_px = 300.0,
                                       .min_range_m = 1.0,
                                       .refine_candidates = 1,
                                       .coarse_on_curve = true};
  double predicted_span_px = 24.0;
  double min_score = 0.8;       // NCC of the left template at its right match
  double max_range_m = 40.0;    // farther points constrain rotation only; dropped
  double max_ray_gap_m = 0.02;  // rays that miss each other by more: a false match
  double pixel_sigma_px = 0.3;  // for the covariance

  std::expected<void, core::InputError> Validate() const;
};

struct StereoPoint {
  core::Vec2 left_px = core::Vec2::Zero(), right_px = core::Vec2::Zero();
  core::Vec3 p_f = core::Vec3::Zero();  // in the rig frame
  double score = 0.0;
};

// The point seen at left_px, or nothing (no match above min_score, out of range, rays apart).
std::optional<StereoPoint> TriangulateFeature(const StereoFrame& frame, const core::Vec2& left_px,
                                              const StereoParams& params,
                                              std::optional<double> predicted_range_m = std::nullopt);

}  // namespace homing::tracker::vo
