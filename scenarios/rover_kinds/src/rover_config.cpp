#include <fmt/format.h>

#include <fmt/ranges.h>
#include <algorithm>

#include <cmath>
#include <set>

#include "homing/scenarios/rover.hpp"

namespace homing::scenarios {

std::string_view ToString(RoverConfig::PoseEstimator estimator) {
  switch (estimator) {
    case RoverConfig::PoseEstimator::kWheels:
      return "wheels";
    case RoverConfig::PoseEstimator::kWheelsImu:
      return "wheels_imu";
    case RoverConfig::PoseEstimator::kVisualOdometry:
      return "vo";
  }
  return "?";
}

std::string_view ToString(RoverConfig::VoCameras cameras) {
  return cameras == RoverConfig::VoCameras::kHazcams ? "hazcams" : "navcams";
}

std::string_view ToString(RoverMotion motion) {
  switch (motion) {
    case RoverMotion::kStraight:
      return "straight";
    case RoverMotion::kCrab:
      return "crab";
    case RoverMotion::kTurnInPlace:
      return "turn_in_place";
  }
  return "?";
}

std::string_view ToString(RoverFault::Kind kind) {
  switch (kind) {
    case RoverFault::Kind::kLeftDropout:
      return "left_dropout";
    case RoverFault::Kind::kRightDropout:
      return "right_dropout";
    case RoverFault::Kind::kOcclusion:
      return "occlusion";
    case RoverFault::Kind::kCloud:
      return "cloud";
  }
  return "?";
}

RoverTrackerConfig FlownTracker() {
  RoverTrackerConfig t;
  t.name = "flown";
  t.params.warp = tracker::target::TemplateWarpMode::kScaleRoll;
  return t;
}

std::vector<RoverTrackerConfig> DefaultRoverTrackers() {
  using tracker::target::TemplateWarpMode;
  std::vector<RoverTrackerConfig> out;
  for (auto [name, warp] : {std::pair{"ncc", TemplateWarpMode::kNone},
                            {"ncc_scale", TemplateWarpMode::kScale},
                            {"flown", TemplateWarpMode::kScaleRoll}}) {
    RoverTrackerConfig t;
    t.name = name;
    t.params.warp = warp;
    out.push_back(t);
  }
  // Seed 000 5.4: NCC with the previous 20x20 template over 100x100 at pyramid level 1
  // (201 px at full resolution; homing's NCC needs an odd side: 21), then the affine stage.
  RoverTrackerConfig fdd;
  fdd.name = "fdd";
  fdd.params.warp = TemplateWarpMode::kNone;
  fdd.params.ncc.search_px = 201;
  fdd.params.affine_refinement = true;
  out.push_back(fdd);
  // The flown tracker plus the affine stage against the original templates.
  RoverTrackerConfig anchored = out[2];
  anchored.name = "flown_affine";
  anchored.params.affine_refinement = true;
  out.push_back(anchored);
  // The flown tracker whose subpixel step fits an affine distortion to the previous
  // template (foreshortening the similarity warp leaves), and that plus the affine stage.
  RoverTrackerConfig fit = out[2];
  fit.name = "flown_fit";
  fit.params.ncc.subpixel = tracker::target::NccParams::Subpixel::kGradientAffine;
  out.push_back(fit);
  fit.name = "flown_fit_affine";
  fit.params.affine_refinement = true;
  out.push_back(fit);
  return out;
}

namespace {

std::expected<void, core::InputError> ValidateMotion(const RoverConfig& c) {
  const double limit_m = 0.45 * c.world.terrain.size_m;
  if (c.motion == RoverMotion::kStraight) {
    if (!(c.end_distance_m > 0.5 && c.start_distance_m > c.end_distance_m && c.start_distance_m < limit_m)) {
      return std::unexpected(core::FieldError(
          "motion.end_distance_m", fmt::format("need 0.5 < end_distance_m < start_distance_m < 0.45 terrain size (got "
                                               "{}, {})",
                                               c.end_distance_m, c.start_distance_m)));
    }
    if (!(c.step_fraction > 0.005 && c.step_fraction < 0.5))
      return std::unexpected(
          core::FieldError("motion.step_fraction", fmt::format("must be in (0.005, 0.5) (got {})", c.step_fraction)));
  } else {
    if (!(c.start_distance_m > 1.0 && c.start_distance_m < limit_m))
      return std::unexpected(
          core::FieldError("motion.start_distance_m", fmt::format("must be in (1, {:.1f}) m", limit_m)));
    if (!(c.step_deg > 0.1 && c.step_deg <= 90.0) || !(c.arc_deg >= c.step_deg && c.arc_deg <= 180.0))
      return std::unexpected(
          core::FieldError(c.step_deg > 0.1 && c.step_deg <= 90.0 ? "motion.arc_deg" : "motion.step_deg",
                           "need 0.1 < step_deg <= 90 and step_deg <= arc_deg <= 180"));
  }
  if (c.skips.empty()) return std::unexpected(core::FieldError("motion.skips", "must not be empty"));
  for (int s : c.skips)
    if (s < 0 || s > 20)
      return std::unexpected(core::FieldError("motion.skips", fmt::format("must be in [0, 20] (got {})", s)));
  if (!(c.slip_mean >= 0.0 && c.slip_mean <= 1.0) || !(c.slip_sigma >= 0.0 && c.slip_sigma < 0.5) ||
      !(c.heading_sigma_deg >= 0.0 && c.heading_sigma_deg < 10.0)) {
    const char* field = !(c.slip_mean >= 0.0 && c.slip_mean <= 1.0)    ? "motion.slip_mean"
                        : !(c.slip_sigma >= 0.0 && c.slip_sigma < 0.5) ? "motion.slip_sigma"
                                                                       : "motion.heading_sigma_deg";
    return std::unexpected(
        core::FieldError(field, "slip_mean must be in [0, 1], slip_sigma in [0, 0.5), heading_sigma_deg in [0, 10)"));
  }
  return {};
}

std::expected<void, core::InputError> ValidateTrackers(const RoverConfig& c) {
  std::set<std::string> names;
  for (const auto& t : c.trackers) {
    if (auto ok = t.params.Validate(); !ok)
      return std::unexpected(core::Within(fmt::format("trackers.{}", t.name), ok.error()));
    if (!names.insert(t.name).second)
      return std::unexpected(core::FieldError("trackers", fmt::format("'{}' named twice", t.name)));
  }
  for (const auto& p : c.peers) {
    if (!IsRoverPeerType(p.type)) {
      return std::unexpected(
          core::FieldError(fmt::format("peers.{}", p.name),
                           fmt::format("unknown type '{}' (one of: {})", p.type, fmt::join(RoverPeerTypes(), ", "))));
    }
    if (p.box_px < 5 || p.box_px > 201)
      return std::unexpected(core::FieldError(fmt::format("peers.{}.box_px", p.name),
                                              fmt::format("must be in [5, 201] (got {})", p.box_px)));
    if (!names.insert(p.name).second)
      return std::unexpected(core::FieldError("peers", fmt::format("'{}' named twice", p.name)));
  }
  return {};
}

}  // namespace

std::expected<void, core::InputError> RoverConfig::Validate() const {
  if (auto ok = world.Validate(); !ok) return std::unexpected(core::Within("world", ok.error()));
  if (target_rock < 0 || target_rock >= static_cast<int>(world.rocks.size())) {
    return std::unexpected(core::FieldError(
        "targets.rock", fmt::format("must index world.rocks (got {} of {})", target_rock, world.rocks.size())));
  }
  if (auto ok = ValidateMotion(*this); !ok) return ok;
  if (auto ok = vo.Validate(); !ok) return std::unexpected(core::Within("vo", ok.error()));
  if (auto ok = hazcam.Validate(); !ok) return ok;
  if (!(vo_step_m >= 0.0 && vo_step_m <= 10.0))
    return std::unexpected(core::FieldError("vo_step_m", fmt::format("must be in [0, 10] (got {})", vo_step_m)));
  if (targets < 1 || targets > 100)
    return std::unexpected(core::FieldError("targets.count", fmt::format("must be in [1, 100] (got {})", targets)));
  if (!trackers.empty() &&
      std::none_of(trackers.begin(), trackers.end(), [&](const auto& t) { return t.name == goal_tracker; }))
    return std::unexpected(
        core::FieldError("goal_tracker", fmt::format("'{}' is not one of the trackers", goal_tracker)));
  if (boundary_targets < 0 || boundary_targets > 4)
    return std::unexpected(
        core::FieldError("targets.boundary", fmt::format("must be in [0, 4] (got {})", boundary_targets)));
  if (navcam.width_px < 64 || navcam.height_px < 64 || navcam.width_px > 8192 || navcam.height_px > 8192 ||
      !(navcam.FocalPx() > 10.0) || !(navcam.baseline_m > 0.0) || navcam.supersampling < 1 ||
      navcam.supersampling > 4) {
    return std::unexpected(core::FieldError(
        "navcam", "size in [64, 8192] px, focal length > 10 px, baseline > 0, supersampling in [1, 4]"));
  }
  for (const auto& f : faults) {
    if (f.first_stop < 0 || f.last_stop < f.first_stop || f.last_stop > 400 ||
        !(f.sun_fraction >= 0.0 && f.sun_fraction <= 1.0)) {
      return std::unexpected(
          core::FieldError("faults", "need 0 <= first_stop <= last_stop <= 400, sun_fraction in [0, 1]"));
    }
  }
  return ValidateTrackers(*this);
}

}  // namespace homing::scenarios
