#include "homing/tracker/vo/stereo_points.hpp"

#include <fmt/core.h>

#include "homing/core/stereo.hpp"

namespace homing::tracker::vo {

std::expected<void, core::InputError> StereoParams::Validate() const {
  if (match.template_px < 5 || match.template_px > 41 || match.template_px % 2 == 0)
    return std::unexpected(
        core::FieldError("template_px", fmt::format("must be odd, 5..41 (got {})", match.template_px)));
  if (match.vertical_tolerance_px < 0 || match.vertical_tolerance_px > 10)
    return std::unexpected(
        core::FieldError("vertical_tolerance_px", fmt::format("must be 0..10 (got {})", match.vertical_tolerance_px)));
  if (!(match.max_disparity_px >= 4.0 && match.max_disparity_px <= 2000.0))
    return std::unexpected(
        core::FieldError("max_disparity_px", fmt::format("must be in [4, 2000] (got {})", match.max_disparity_px)));
  if (!(match.min_range_m > 0.01 && match.min_range_m < 100.0))
    return std::unexpected(
        core::FieldError("min_range_m", fmt::format("must be in (0.01, 100) (got {})", match.min_range_m)));
  if (match.refine_candidates < 1 || match.refine_candidates > 10)
    return std::unexpected(
        core::FieldError("refine_candidates", fmt::format("must be 1..10 (got {})", match.refine_candidates)));
  if (!(predicted_span_px >= 2.0 && predicted_span_px <= match.max_disparity_px))
    return std::unexpected(core::FieldError(
        "predicted_span_px", fmt::format("must be in [2, max_disparity_px] (got {})", predicted_span_px)));
  if (!(min_score > -1.0 && min_score < 1.0))
    return std::unexpected(core::FieldError("min_score", fmt::format("must be in (-1, 1) (got {})", min_score)));
  if (!(max_range_m > match.min_range_m && max_range_m <= 1e4))
    return std::unexpected(
        core::FieldError("max_range_m", fmt::format("must be in (min_range_m, 1e4] (got {})", max_range_m)));
  if (!(max_ray_gap_m > 0.0 && max_ray_gap_m <= 10.0))
    return std::unexpected(
        core::FieldError("max_ray_gap_m", fmt::format("must be in (0, 10] (got {})", max_ray_gap_m)));
  return {};
}

std::optional<StereoPoint> TriangulateFeature(const StereoFrame& frame, const core::Vec2& left_px,
                                              const StereoParams& params, std::optional<double> predicted_range_m) {
  target::PointStereoMatchParams match = params.match;
  if (predicted_range_m) match.max_disparity_px = params.predicted_span_px;
  const auto m = target::MatchPointStereo(frame.left, frame.right, frame.left_cam, frame.right_cam, left_px, match,
                                          predicted_range_m);
  if (!m || !(m->score >= params.min_score)) return std::nullopt;
  const auto l = frame.left_cam.Unproject(left_px);
  const auto r = frame.right_cam.Unproject(m->right_px);
  if (!l || !r) return std::nullopt;
  const auto t = core::TriangulateMidpoint(*l, *r);
  if (!t || !(t->range_m <= params.max_range_m) || !(t->gap_m <= params.max_ray_gap_m)) return std::nullopt;
  return StereoPoint{left_px, m->right_px, t->point, m->score};
}

}  // namespace homing::tracker::vo
