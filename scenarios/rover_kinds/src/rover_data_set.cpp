#include "homing/scenarios/rover_data_set.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>

#include <fmt/format.h>

#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec2;
using core::Vec3;

// Where the traverse starts (truth and estimate alike): straight and turn in place at
// start_distance_m in front of (turn: beside, the rock at +arc/2 off the heading) the
// rock; crab on the circle of that radius at azimuth -arc/2, facing the rock.
PlanarPose StartPose(const RoverConfig& c, const Vec3& rock) {
  const double half_arc = 0.5 * c.arc_deg * core::kDeg;
  switch (c.motion) {
    case RoverMotion::kStraight:
      return {rock.x() - c.start_distance_m, rock.y(), 0.0};
    case RoverMotion::kCrab:
      return {rock.x() - c.start_distance_m * std::cos(-half_arc), rock.y() - c.start_distance_m * std::sin(-half_arc),
              -half_arc};
    case RoverMotion::kTurnInPlace:
      return {rock.x() - c.start_distance_m, rock.y(), -half_arc};
  }
  return {};
}

// The next command from the pose estimate, or none when the traverse is over: straight
// steps of step_fraction of the estimated distance down to end_distance_m; crab steps of
// step_deg around the rock at the estimated distance, turning to keep facing it (seed
// 001 5.2); turns in place of step_deg (5.3).
std::optional<RoverCommand> NextCommand(const RoverConfig& c, const SE3& sMr_est, const Vec3& rock, int k) {
  const double estimated = (rock - sMr_est.translation()).head<2>().norm();
  const int arc_steps = static_cast<int>(std::lround(c.arc_deg / c.step_deg));
  const double d = c.step_deg * core::kDeg;
  switch (c.motion) {
    case RoverMotion::kStraight: {
      if (estimated <= c.end_distance_m + 1e-9) return std::nullopt;
      return RoverCommand{std::min(c.step_fraction * estimated, estimated - c.end_distance_m), 0.0, 0.0};
    }
    case RoverMotion::kCrab:  // rock ahead at R: the circle's next point is R (1 - cos d, -sin d)
      if (k >= arc_steps) return std::nullopt;
      return RoverCommand{estimated * (1.0 - std::cos(d)), -estimated * std::sin(d), d};
    case RoverMotion::kTurnInPlace:
      if (k >= arc_steps) return std::nullopt;
      return RoverCommand{0.0, 0.0, d};
  }
  return std::nullopt;
}

// The faults active at stop k, applied to its pair after rendering (a cloud is applied
// before: it changes the lighting the pair is rendered under).
sim::Lighting LightingAt(const RoverConfig& c, const sim::RoverWorld& world, int k) {
  sim::Lighting l = world.lighting();
  for (const auto& f : c.faults)
    if (f.kind == RoverFault::Kind::kCloud && k >= f.first_stop && k <= f.last_stop)
      for (auto& sun : l.suns) sun.irradiance *= f.sun_fraction;
  return l;
}

void ApplyImageFaults(const RoverConfig& c, const sim::RoverWorld& world, const core::CahvorCamera& left_true,
                      const core::CahvorCamera& right_true, double distance_m, int k, cv::Mat& left, cv::Mat& right) {
  for (const auto& f : c.faults) {
    if (k < f.first_stop || k > f.last_stop) continue;
    if (f.kind == RoverFault::Kind::kLeftDropout) left.setTo(0.0f);
    if (f.kind == RoverFault::Kind::kRightDropout) right.setTo(0.0f);
    if (f.kind != RoverFault::Kind::kOcclusion) continue;
    const double radius_px =
        1.2 * c.navcam.FocalPx() * c.world.rocks[c.target_rock].rock.radii_m.y() / std::max(distance_m, 0.5);
    cv::RNG rng(static_cast<std::uint64_t>(1000 + k));
    for (auto [image, cam] : {std::pair{&left, &left_true}, std::pair{&right, &right_true}}) {
      const auto centre = cam->Project(world.RockCentre(c.target_rock));
      if (!centre) continue;
      cv::Mat texture(image->size(), CV_32F), mask = cv::Mat::zeros(image->size(), CV_8U);
      rng.fill(texture, cv::RNG::UNIFORM, 0.05, 0.25);  // a dark, grainy occluder (dust, the arm)
      cv::circle(mask, cv::Point(int(centre->pixel.x()), int(centre->pixel.y())), int(radius_px), 255, cv::FILLED);
      texture.copyTo(*image, mask);
    }
  }
}

double Heading(const SE3& sMr) {
  const Vec3 x = sMr.rotation().col(0);
  return std::atan2(x.y(), x.x());
}

}  // namespace

RoverPoses RoverPoses::Start(const sim::RoverWorld& world, const PlanarPose& start) {
  return {start, start.heading_rad, world.SettledPose(start.x_m, start.y_m, start.heading_rad)};
}

double ExecuteCommand(const sim::RoverWorld& world, const RoverCommand& command, double slip, double turn_error_rad,
                      RoverPoses& poses, bool imu) {
  // Truth: the command with slip along the motion (clamped to [0, 1]: 100 % slip goes
  // nowhere) and a heading error; the estimate: the command (odometry) with the IMU's
  // pitch and roll.
  PlanarPose& truth = poses.truth;
  const double moved = 1.0 - std::clamp(slip, 0.0, 1.0);
  const double psi = truth.heading_rad + turn_error_rad;
  truth.x_m += moved * (command.forward_m * std::cos(psi) - command.left_m * std::sin(psi));
  truth.y_m += moved * (command.forward_m * std::sin(psi) + command.left_m * std::cos(psi));
  truth.heading_rad += command.turn_rad + turn_error_rad;
  const Vec3 t_est =
      poses.sMr_est.translation() + poses.sMr_est.rotation() * Vec3(command.forward_m, command.left_m, 0);
  poses.heading_est += command.turn_rad;
  const SE3 next_true = poses.TrueSMr(world);
  poses.sMr_est =
      imu ? SE3(next_true.rotation() * core::ExpSO3(Vec3(0, 0, poses.heading_est - Heading(next_true))), t_est)
          : SE3(core::ExpSO3(Vec3(0, 0, poses.heading_est)), t_est);
  return moved;
}

std::optional<Vec3> OnRock(const sim::RoverWorld& world, const core::CahvorCamera& cam, int rock, const Vec2& px) {
  const auto ray = cam.Unproject(px);
  if (!ray) return std::nullopt;
  const auto hit = world.Intersect(ray->origin, ray->direction);
  if (!hit || hit->rock != rock) return std::nullopt;
  return hit->p_s;
}

std::expected<tracker::vo::StereoFrame, core::Error> NavcamVoFrame(const NavcamRig& rig, const arm::MastAngles& angles,
                                                                   const cv::Mat& left, const cv::Mat& right) {
  const auto body = rig.Models(SE3::Identity(), angles);
  if (!body) return std::unexpected(core::Error::Internal("camera models: " + body.error()));
  return tracker::vo::StereoFrame{left, right, {core::Camera(body->first)}, {core::Camera(body->second)}};
}

std::expected<void, core::Error> StepVisualOdometry(const RoverConfig& c, const tracker::vo::StereoFrame& frame,
                                                    int stop, VoTrack& vo, RoverPoses& poses, VoLog& log) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!vo.keyframe) {
    vo.keyframe = tracker::vo::MakeKeyframe(frame, c.vo);
  } else {
    const SE3 r1Mr0_predicted = poses.sMr_est.Inverse() * vo.sMr_keyframe;
    tracker::vo::VoUpdate u = tracker::vo::UpdateVisualOdometry(*vo.keyframe, frame, r1Mr0_predicted, c.vo);
    ++log.steps;
    if (u.converged) {
      ++log.converged;
      poses.sMr_est = vo.sMr_keyframe * u.r1Mr0.Inverse();
      poses.heading_est = Heading(poses.sMr_est);
    } else {
      log.failures.push_back(fmt::format("stop {}: {}", stop, tracker::vo::ToString(u.failure)));
    }
    vo.keyframe = std::move(u.next);
  }
  log.ms_total += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  vo.sMr_keyframe = poses.sMr_est;
  return {};
}

std::optional<HazcamView> MakeHazcams(const RoverConfig& c) {
  std::optional<HazcamView> hazcams;
  if (c.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry &&
      c.vo_cameras == RoverConfig::VoCameras::kHazcams)
    hazcams.emplace(c.hazcam, c.navcam);
  return hazcams;
}

std::expected<tracker::vo::StereoFrame, core::Error> VoFrame(const RoverConfig& c, const NavcamRig& rig,
                                                             std::optional<HazcamView>& hazcams,
                                                             const arm::MastAngles& angles, const cv::Mat& left,
                                                             const cv::Mat& right, const sim::RoverWorld& world,
                                                             const SE3& sMr_true, int k, double& render_ms) {
  if (!hazcams) return NavcamVoFrame(rig, angles, left, right);
  const auto t0 = std::chrono::steady_clock::now();
  auto [l, r] =
      hazcams->rig.Render(hazcams->renderer, world, LightingAt(c, world, k), sMr_true, c.seed, k, hazcams->buffers);
  render_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return hazcams->rig.Frame(l, r);
}

// The command driven (the pose estimate and its wheels-and-IMU twin on the same draws);
// VO on the hazcams splits it into parts of at most vo_step_m with a hazcam pair and a VO
// update after each but the last (MER's practice: the near field must overlap from pair
// to pair), the slip and heading error shared out over the parts.
std::expected<double, core::Error> DriveWithVoStops(const RoverConfig& c, const sim::RoverWorld& world,
                                                    const RoverCommand& command, double slip, double turn_error, int k,
                                                    std::optional<HazcamView>& hazcams, VoTrack& vo, RoverPoses& poses,
                                                    RoverPoses& wheel_twin, DataSet& data, double& render_ms) {
  const double step_m = std::hypot(command.forward_m, command.left_m);
  const int parts = hazcams && c.vo_step_m > 0.0 ? std::max(1, int(std::ceil(step_m / c.vo_step_m - 1e-9))) : 1;
  const RoverCommand part{command.forward_m / parts, command.left_m / parts, command.turn_rad / parts};
  const bool imu = c.pose_estimator != RoverConfig::PoseEstimator::kWheels;
  double moved = 0.0;
  for (int i = 0; i < parts; ++i) {
    moved = ExecuteCommand(world, part, slip, turn_error / parts, poses, imu);
    ExecuteCommand(world, part, slip, turn_error / parts, wheel_twin);
    if (i + 1 == parts) break;
    const auto t0 = std::chrono::steady_clock::now();
    auto [l, r] = hazcams->rig.Render(hazcams->renderer, world, LightingAt(c, world, k), poses.TrueSMr(world), c.seed,
                                      1000 + 64 * k + i, hazcams->buffers);
    render_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (auto ok = StepVisualOdometry(c, hazcams->rig.Frame(l, r), k, vo, poses, data.vo); !ok)
      return std::unexpected(ok.error());
  }
  return moved;
}

std::expected<DataSet, core::Error> CollectDataSet(const RoverConfig& c, const sim::RoverWorld& world,
                                                   const NavcamRig& rig) {
  std::optional<HazcamView> hazcams = MakeHazcams(c);
  const sim::Renderer renderer(core::Camera(rig.pinhole()), {.supersampling = c.navcam.supersampling});
  const Vec3 rock = world.RockCentre(c.target_rock);
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> slip(c.slip_mean, c.slip_sigma), heading(0.0, c.heading_sigma_deg * core::kDeg);
  RoverPoses poses = RoverPoses::Start(world, StartPose(c, rock));  // the estimate starts exact
  RoverPoses wheel_twin = poses;                                    // wheels and IMU on the same draws, never corrected
  const SE3& sMr_est = poses.sMr_est;
  using Estimator = RoverConfig::PoseEstimator;
  VoTrack vo;
  DataSet data;
  double commanded_m = 0.0, render_ms = 0.0;
  sim::RenderOutput buffers;
  NavcamExposure exposure;
  for (int k = 0; k < 400; ++k) {
    const SE3 sMr_true = poses.TrueSMr(world);
    const auto angles = rig.Point(sMr_est, rock);  // pointed through the wheels' prediction
    if (!angles) return std::unexpected(core::Error::Internal("mast pointing: " + angles.error()));
    auto true_models = rig.Models(sMr_true, *angles);
    if (!true_models) return std::unexpected(core::Error::Internal("camera models"));
    const auto t0 = std::chrono::steady_clock::now();
    auto [left, right] =
        rig.Render(renderer, world, LightingAt(c, world, k), sMr_true, *angles, c.seed, k, buffers, exposure);
    data.exposures.push_back(exposure);
    render_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double distance_m = (rock - sMr_true.translation()).head<2>().norm();
    ApplyImageFaults(c, world, true_models->first, true_models->second, distance_m, k, left, right);
    if (c.pose_estimator == Estimator::kVisualOdometry) {
      auto frame = VoFrame(c, rig, hazcams, *angles, left, right, world, sMr_true, k, render_ms);
      if (!frame) return std::unexpected(frame.error());
      if (auto ok = StepVisualOdometry(c, *frame, k, vo, poses, data.vo); !ok) return std::unexpected(ok.error());
    }
    auto models = rig.Models(sMr_est, *angles);  // the tracker's prediction: the pose estimate's
    if (!models) return std::unexpected(core::Error::Internal("camera models"));
    DataStop stop;
    stop.stop = {left, right, models->first, models->second};
    stop.left_true = true_models->first, stop.commanded_since_last_m = commanded_m;
    stop.distance_m = distance_m;
    data.stops.push_back(std::move(stop));
    data.odometry_error_m = (sMr_est.translation() - sMr_true.translation()).norm();
    data.wheel_error_m = (wheel_twin.sMr_est.translation() - sMr_true.translation()).norm();
    const auto command = NextCommand(c, sMr_est, rock, k);
    if (!command) break;
    const double turn_error = heading(rng);  // drawn in this order since the first campaigns
    const double slip_draw = slip(rng);
    auto moved =
        DriveWithVoStops(c, world, *command, slip_draw, turn_error, k, hazcams, vo, poses, wheel_twin, data, render_ms);
    if (!moved) return std::unexpected(moved.error());
    const double commanded_step_m = std::hypot(command->forward_m, command->left_m);
    if (commanded_step_m > 1e-9)
      data.slip_pct.push_back(100.0 * (1.0 - *moved)), data.travelled_m += *moved * commanded_step_m;
    commanded_m = std::hypot(command->forward_m, command->left_m);
  }
  data.render_ms_per_pair = render_ms / data.stops.size();
  return data;
}

StepSize StepOf(const RoverConfig& c, int skip) {
  const double n = skip + 1;
  switch (c.motion) {
    case RoverMotion::kStraight:
      return {100.0 * (1.0 - std::pow(1.0 - c.step_fraction, n)), 0.0};
    case RoverMotion::kCrab:  // the chord of n steps over the radius
      return {100.0 * 2.0 * std::sin(0.5 * n * c.step_deg * core::kDeg), n * c.step_deg};
    case RoverMotion::kTurnInPlace:
      return {0.0, n * c.step_deg};
  }
  return {};
}

namespace {

// p_s seen, unoccluded and inside the image, from the camera (a crab arc turns faces away).
bool VisibleFrom(const sim::RoverWorld& world, const core::CahvorCamera& cam, const Vec3& p_s, int margin_px) {
  const auto px = cam.Project(p_s);
  if (!px || px->pixel.x() < margin_px || px->pixel.y() < margin_px ||
      px->pixel.x() > cam.cahv.width_px - 1 - margin_px || px->pixel.y() > cam.cahv.height_px - 1 - margin_px) {
    return false;
  }
  const Vec3 dir = (p_s - cam.cahv.C).normalized();
  const auto hit = world.Intersect(cam.cahv.C, dir);
  return hit && (hit->p_s - p_s).norm() < 5e-3;
}

// The operating guideline (seed 001 5.2) at the traverse's end too: p_s visible from the
// last stop's camera with its whole template on the rock there (a face that turns to a
// ledge or a silhouette as the view steepens is no place for a target).
bool OnFaceAtTheEnd(const sim::RoverWorld& world, const core::CahvorCamera& last, int rock, const Vec3& p_s,
                    double half_px) {
  if (!VisibleFrom(world, last, p_s, static_cast<int>(half_px) + 2)) return false;
  const auto px = last.Project(p_s);
  for (const Vec2& d :
       {Vec2(half_px, half_px), Vec2(-half_px, half_px), Vec2(half_px, -half_px), Vec2(-half_px, -half_px)})
    if (!OnRock(world, last, rock, px->pixel + d)) return false;
  return true;
}

// The boundary target: straight above the rock's image centre, the first row whose
// template's upper half leaves the rock (the template straddles the silhouette).
std::optional<PickedTarget> BoundaryTarget(const sim::RoverWorld& world, const core::CahvorCamera& cam, int rock,
                                           const Vec2& centre_px, double radius_px, double half_px) {
  for (double dv = 0.0; dv < 1.5 * radius_px; dv += 1.0) {
    const Vec2 px = centre_px - Vec2(0.0, dv);
    const auto p = OnRock(world, cam, rock, px);
    if (!p) return std::nullopt;  // left the rock before the template reached its edge
    if (!OnRock(world, cam, rock, px - Vec2(0.0, half_px)))
      return PickedTarget{.designated_px = px, .p_s = *p, .designated_s = *p, .boundary = true};
  }
  return std::nullopt;
}

}  // namespace

std::vector<PickedTarget> PickTargets(const RoverConfig& c, const sim::RoverWorld& world, const DataSet& data,
                                      int template_px) {
  const DataStop& first = data.stops.front();
  const core::CahvorCamera& cam = first.left_true;
  const auto centre = cam.Project(world.RockCentre(c.target_rock));
  if (!centre) return {};
  const double radius_px = c.navcam.FocalPx() * c.world.rocks[c.target_rock].rock.radii_m.y() / first.distance_m;
  const double h = 0.5 * template_px + 2.0;
  const DataStop& last = data.stops.back();  // the template keeps its pixel size: h there too
  std::vector<PickedTarget> out;
  for (int line = 0; line < 2; ++line) {
    const int wanted = line == 0 ? (c.targets + 1) / 2 : c.targets / 2;
    const double v = centre->pixel.y() + (line == 0 ? -0.12 : 0.18) * radius_px;
    std::vector<PickedTarget> valid;  // a fine sweep across the face, then evenly spaced picks
    for (int i = 0; i <= 200; ++i) {
      const Vec2 px(centre->pixel.x() + radius_px * (-0.9 + 1.8 * i / 200.0), v);
      auto p = OnRock(world, cam, c.target_rock, px);
      for (const Vec2& d : {Vec2(h, h), Vec2(-h, h), Vec2(h, -h), Vec2(-h, -h)})
        p = p && OnRock(world, cam, c.target_rock, px + d) ? p : std::nullopt;
      if (p && !OnFaceAtTheEnd(world, last.left_true, c.target_rock, *p, h)) p = std::nullopt;
      if (p) valid.push_back({.designated_px = px, .p_s = *p, .designated_s = *p, .boundary = false});
    }
    for (int j = 0; j < wanted && !valid.empty(); ++j) {  // the central 70 % of the face, evenly
      const double f = wanted == 1 ? 0.5 : 0.15 + 0.7 * j / (wanted - 1);
      out.push_back(valid[static_cast<std::size_t>(std::lround(f * (valid.size() - 1)))]);
    }
  }
  for (int b = 0; b < c.boundary_targets; ++b) {
    const Vec2 shifted = centre->pixel + Vec2((b - 0.5 * (c.boundary_targets - 1)) * 2.0 * h, 0.0);
    if (auto t = BoundaryTarget(world, cam, c.target_rock, shifted, radius_px, 0.5 * template_px)) out.push_back(*t);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    PickedTarget& t = out[i];
    t.designated_s = t.p_s;
    if (c.designation != RoverConfig::Designation::kSitePoint) continue;
    // The given point is off by the map's error; what the tracker then follows is the
    // surface point where it projects (the scored truth).
    std::mt19937_64 rng(c.seed * 7919 + i);
    std::normal_distribution<double> n(0.0, c.designation_sigma_m);
    t.designated_s = t.p_s + Vec3(n(rng), n(rng), n(rng));
    const auto px = cam.Project(t.designated_s);
    const auto hit = px ? OnRock(world, cam, c.target_rock, px->pixel) : std::nullopt;
    if (hit) t.designated_px = px->pixel, t.p_s = *hit;
  }
  return out;
}

}  // namespace homing::scenarios
