#include "homing/tracker/edge/edge_params.hpp"

#include <fmt/format.h>

#include <cmath>

namespace homing::tracker::edge {

std::expected<void, core::InputError> EdgeTrackerParams::Validate() const {
  if (!(sample_step_px >= 1.0))
    return std::unexpected(core::FieldError("sample_step_px", fmt::format("must be >= 1 (got {})", sample_step_px)));
  if (search_range_px < 1 || search_range_px > 100) {
    return std::unexpected(
        core::FieldError("search_range_px", fmt::format("must be in [1, 100] (got {})", search_range_px)));
  }
  if (!(sigma_px > 0.0))
    return std::unexpected(core::FieldError("sigma_px", fmt::format("must be > 0 (got {})", sigma_px)));
  if (max_iterations < 1)
    return std::unexpected(core::FieldError("max_iterations", fmt::format("must be >= 1 (got {})", max_iterations)));
  if (!(min_contrast > 0.0))
    return std::unexpected(core::FieldError("min_contrast", fmt::format("must be > 0 (got {})", min_contrast)));
  if (!(contrast_ratio_min > 0.0 && contrast_ratio_min < 1.0 && contrast_ratio_max > 1.0)) {
    return std::unexpected(core::FieldError("need", "0 < contrast_ratio_min < 1 < contrast_ratio_max"));
  }
  if (!(face_appear_deg > 0.0 && face_appear_deg <= face_disappear_deg && face_disappear_deg <= 90.0)) {
    return std::unexpected(core::FieldError(
        "need",
        fmt::format("0 < face_appear_deg ({}) <= face_disappear_deg ({}) <= 90", face_appear_deg, face_disappear_deg)));
  }
  if (hypotheses < 1 || hypotheses > kMaxEdgeHypotheses) {
    return std::unexpected(
        core::FieldError("hypotheses", fmt::format("must be in [1, {}] (got {})", kMaxEdgeHypotheses, hypotheses)));
  }
  if (mask_half_length_px < 0 || mask_half_length_px > 10) {
    return std::unexpected(
        core::FieldError("mask_half_length_px", fmt::format("must be in [0, 10] (got {})", mask_half_length_px)));
  }
  if (!(min_valid_fraction >= 0.0 && min_valid_fraction <= 1.0)) {
    return std::unexpected(
        core::FieldError("min_valid_fraction", fmt::format("must be in [0, 1] (got {})", min_valid_fraction)));
  }
  return estimator.Validate();
}

}  // namespace homing::tracker::edge
