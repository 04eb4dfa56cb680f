// nn_tracker's configuration: its drive fields and their ranges, and its checks.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "homing/scenarios/nn_drive.hpp"
#include "homing/tracker/target/profile_features.hpp"

namespace homing::scenarios {

const core::OptionTable<NnDriveConfig>& NnDriveFields() {
  static const core::OptionTable<NnDriveConfig> table = [] {
    core::OptionTable<NnDriveConfig> t;
    t.Real("frame_rate_hz", &NnDriveConfig::frame_rate_hz, 0.1, 100.0, "Hz", "the camera's frame rate");
    t.Real("speed_m_s", &NnDriveConfig::speed_m_s, 0.001, 5.0, "m/s", "the rover's speed");
    t.Real("k1", &NnDriveConfig::k1, 0.0, 100.0, "", "the steering gain (seed 003 k1)");
    t.Real("max_steering_deg", &NnDriveConfig::max_steering_deg, 1.0, 60.0, "deg", "the steering angle limit");
    t.Real("start_distance_m", &NnDriveConfig::start_distance_m, 0.5, 100.0, "m", "camera to the features' centroid");
    t.Real("start_bearing_deg", &NnDriveConfig::start_bearing_deg, 0.0, 30.0, "deg",
           "each run starts with the rock up to this off its heading");
    t.Real("goal_distance_m", &NnDriveConfig::goal_distance_m, 0.2, 100.0, "m", "the drive ends when D* reaches it");
    t.Real("goal_tolerance_m", &NnDriveConfig::goal_tolerance_m, 0.0, 10.0, "m",
           "reached: the true distance within this of the goal");
    t.Real("heading_sigma_deg", &NnDriveConfig::heading_sigma_deg, 0.0, 10.0, "deg",
           "per frame, the steering's execution error");
    t.Integer("max_frames", &NnDriveConfig::max_frames, 1, 100000, "frames", "a drive's frames at most");
    t.Integer("max_lost_frames", &NnDriveConfig::max_lost_frames, 1, 100000, "frames",
              "lost this many frames in a row: the drive ends");
    t.Real("feature_half_separation_m", &NnDriveConfig::feature_half_separation_m, 0.01, 10.0, "m",
           "the two features: this left and right of the rock's centre");
    return t;
  }();
  return table;
}

namespace {

core::InputError FieldError(std::string field, std::string message) {
  return core::InputError{{}, 0, 0, std::move(field), std::move(message)};
}

std::expected<void, core::InputError> ValidateCameraAndSurfaces(const NnDriveConfig& c) {
  const auto& k = c.camera;
  if (k.width_px < 64 || k.height_px < 48 || k.width_px > 4096 || k.height_px > 4096 || !(k.hfov_deg >= 5.0) ||
      !(k.hfov_deg <= 120.0) || !(k.height_m > 0.05 && k.height_m < 5.0) || !(std::abs(k.tilt_deg) <= 60.0))
    return std::unexpected(
        FieldError("camera", "size 64x48..4096 px, hfov_deg in [5, 120], height_m in (0.05, 5), tilt_deg within 60"));
  if (c.surfaces.empty() || c.surfaces.size() > 20) return std::unexpected(FieldError("surfaces", "1..20 needed"));
  for (std::size_t i = 0; i < c.surfaces.size(); ++i) {
    const auto& s = c.surfaces[i];
    if (s.runs < 1 || s.runs > 200 || !(s.slip_mean >= 0.0 && s.slip_mean < 1.0) ||
        !(s.slip_sigma >= 0.0 && s.slip_sigma <= 1.0) || !(s.slope_deg >= 0.0 && s.slope_deg <= 30.0))
      return std::unexpected(FieldError(fmt::format("surfaces[{}]", i),
                                        fmt::format("{}: runs 1..200, slip_mean in [0, 1), slip_sigma in [0, 1], "
                                                    "slope_deg in [0, 30]",
                                                    s.name)));
  }
  return {};
}

}  // namespace

std::expected<void, core::InputError> NnDriveConfig::Validate() const {
  if (auto ok = world.Validate(); !ok) return std::unexpected(core::Within("world", ok.error()));
  if (target_rock < 0 || target_rock >= static_cast<int>(world.rocks.size()))
    return std::unexpected(FieldError("target_rock", fmt::format("must index world.rocks (got {})", target_rock)));
  if (auto ok = ValidateCameraAndSurfaces(*this); !ok) return ok;
  if (extractors.empty()) return std::unexpected(FieldError("extractors", "at least one"));
  for (const auto& e : extractors)
    if (e != "NCC" && !tracker::target::ParseProfileExtractor(e))
      return std::unexpected(
          FieldError("extractors", fmt::format("unknown '{}' (HV, HVMean, HVMeanGradient, NCC)", e)));
  if (std::find(extractors.begin(), extractors.end(), goal_extractor) == extractors.end())
    return std::unexpected(FieldError("goal_extractor", fmt::format("'{}' is not one of the extractors: name the one "
                                                                    "the goal judges",
                                                                    goal_extractor)));
  if (auto ok = rbf.Validate(); !ok) return std::unexpected(core::Within("rbf", ok.error()));
  if (ncc_template_px < 5 || ncc_template_px > 101 || ncc_template_px % 2 == 0)
    return std::unexpected(FieldError("ncc.template_px", "must be odd, in 5..101"));
  if (!(ncc_min_score > -1.0 && ncc_min_score < 1.0))
    return std::unexpected(FieldError("ncc.min_score", "must be in (-1, 1)"));
  if (auto ok = NnDriveFields().CheckValues(*this, "drive."); !ok) return ok;
  if (!(wrong_px >= kMinWrongPx && wrong_px <= kMaxWrongPx))
    return std::unexpected(
        FieldError("wrong_px", fmt::format("must be in [{}, {}] px (got {})", kMinWrongPx, kMaxWrongPx, wrong_px)));
  if (!(goal_distance_m < start_distance_m))
    return std::unexpected(
        FieldError("drive.goal_distance_m", fmt::format("must be under start_distance_m (got {})", goal_distance_m)));
  return {};
}

}  // namespace homing::scenarios
