#pragma once
// Parameters of the moving-edge tracker (seed 004 section II): sample step S, search
// range R, at most K virtual-visual-servoing iterations, the robust estimator, and the
// moving-edge likelihood test. A band of the model tracker (tracker/model_level.hpp) has
// its own (seed 004 Table I; presets.hpp).
#include <expected>
#include <string>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/core/robust_weights.hpp"

namespace homing::tracker::edge {

inline constexpr int kMaxEdgeHypotheses = 4;

struct EdgeTrackerParams {
  double sample_step_px = 10.0;  // S
  int search_range_px = 6;       // R, each side of the projected edge
  int max_iterations = 5;        // K
  double convergence_px = 1e-3;  // stop when the pose step moves sites less than this (rms)
  double min_contrast = 8.0;     // minimum gradient (grey levels per px) of a moving edge
  // A match must keep the contrast of the site's last match within these ratios (ViSP's
  // mu1, mu2); the sign must be the same.
  double contrast_ratio_min = 0.4;
  double contrast_ratio_max = 2.5;
  int hypotheses = 3;           // candidate edges kept per site (1: the strongest only, as in seed 004)
  int mask_half_length_px = 1;  // the oriented mask averages 2 m + 1 samples along the edge
  // A face gives edges from when it is seen within face_appear_deg of its normal until
  // beyond face_disappear_deg (ViSP's angle_appear / angle_disappear).
  double face_appear_deg = 65.0;
  double face_disappear_deg = 75.0;
  int border_px = 8;                 // sites this close to the image border are discarded
  double min_valid_fraction = 0.25;  // below this fraction of found sites the frame is a loss
  double sigma_px = 1.0;             // a site's residual standard deviation, for combining modalities
  core::MEstimatorParams estimator{core::MEstimator::kTukey, 4.6851, 1.345, 2.3849, 0.5};  // scale floor 0.5 px

  std::expected<void, core::InputError> Validate() const;
};

}  // namespace homing::tracker::edge
