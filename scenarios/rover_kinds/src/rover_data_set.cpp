#include "homing/scenarios/rover_data_set.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <tuple>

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

namespace {

// The estimator a traverse runs: the pose estimate, its wheels-and-IMU twin on the same
// draws (never corrected), and VO's state between stops.
struct TraverseEstimator {
  RoverPoses poses;
  RoverPoses wheel_twin;
  VoTrack vo;
};

// A stop's pose estimate as the loop records it: the rock centre's frame (site axes) in the
// rover's, rMo = sMr^-1 sMo, so that its error is seed 004's measure, % of the distance to
// the rock, beside the attitude's; NORMAL, or LOST when VO ran and failed (the prediction
// stands in).
struct TraverseStop {
  SE3 rMo;
  bool vo_failed = false;
};

SE3 RockInRover(const SE3& sMr, const Vec3& rock_s) { return sMr.Inverse() * SE3(core::Mat3::Identity(), rock_s); }

// The traverse on the one frame loop: Acquire renders stop k's pair with the mast aimed
// through the estimate (and the faults); Track runs the pose estimator (VO when it is the
// estimator) and keeps the stop; Act commands the next step and drives it with slip.
class DataSetTraverse {
 public:
  DataSetTraverse(const RoverConfig& c, const sim::RoverWorld& world, const NavcamRig& rig)
      : c_(c),
        world_(world),
        rig_(rig),
        hazcams_(MakeHazcams(c)),
        renderer_(core::Camera(rig.pinhole()), {.supersampling = c.navcam.supersampling}),
        rock_(world.RockCentre(c.target_rock)),
        rng_(c.seed),
        slip_(c.slip_mean, c.slip_sigma),
        heading_(0.0, c.heading_sigma_deg * core::kDeg) {}

  TraverseEstimator Start() const {
    TraverseEstimator e{RoverPoses::Start(world_, StartPose(c_, rock_)), {}, {}};  // the estimate starts exact
    e.wheel_twin = e.poses;
    return e;
  }

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, TraverseEstimator& e) {
    if (k >= 400) return std::nullopt;
    sMr_true_ = e.poses.TrueSMr(world_);
    auto angles = rig_.Point(e.poses.sMr_est, rock_);  // pointed through the wheels' prediction
    if (!angles) return std::unexpected(core::Error::Internal("mast pointing: " + angles.error()));
    angles_ = *angles;
    auto true_models = rig_.Models(sMr_true_, angles_);
    if (!true_models) return std::unexpected(core::Error::Internal("camera models"));
    left_true_ = true_models->first;
    const auto t0 = std::chrono::steady_clock::now();
    std::tie(left_, right_) =
        rig_.Render(renderer_, world_, LightingAt(c_, world_, k), sMr_true_, angles_, c_.seed, k, buffers_, exposure_);
    data_.exposures.push_back(exposure_);
    render_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    distance_m_ = (rock_ - sMr_true_.translation()).head<2>().norm();
    ApplyImageFaults(c_, world_, true_models->first, true_models->second, distance_m_, k, left_, right_);
    AcquiredFrame f;
    f.image = left_;
    f.t_s = k;
    f.phase = std::string(ToString(c_.motion));
    f.truth = Truth::Pose(RockInRover(sMr_true_, rock_));  // scoring only
    return f;
  }

  std::expected<TraverseStop, core::Error> Track(TraverseEstimator& e, const AcquiredFrame&) {
    const int failures = static_cast<int>(data_.vo.failures.size());
    if (c_.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry) {
      auto frame = VoFrame(c_, rig_, hazcams_, angles_, left_, right_, world_, sMr_true_, stop(), render_ms_);
      if (!frame) return std::unexpected(frame.error());
      if (auto ok = StepVisualOdometry(c_, *frame, stop(), e.vo, e.poses, data_.vo); !ok)
        return std::unexpected(ok.error());
    }
    auto models = rig_.Models(e.poses.sMr_est, angles_);  // the tracker's prediction: the pose estimate's
    if (!models) return std::unexpected(core::Error::Internal("camera models"));
    DataStop s;
    s.stop = {left_, right_, {models->first}, {models->second}};
    s.left_true = left_true_, s.commanded_since_last_m = commanded_m_;
    s.distance_m = distance_m_;
    data_.stops.push_back(std::move(s));
    data_.odometry_error_m = (e.poses.sMr_est.translation() - sMr_true_.translation()).norm();
    data_.wheel_error_m = (e.wheel_twin.sMr_est.translation() - sMr_true_.translation()).norm();
    return TraverseStop{RockInRover(e.poses.sMr_est, rock_), static_cast<int>(data_.vo.failures.size()) > failures};
  }

  std::expected<bool, core::Error> Act(int k, TraverseEstimator& e, const std::expected<TraverseStop, core::Error>& r,
                                       const FrameRecord&) {
    if (!r) return std::unexpected(r.error());
    const auto command = NextCommand(c_, e.poses.sMr_est, rock_, k);
    if (!command) return false;
    const double turn_error = heading_(rng_);  // drawn in this order: the shipped results depend on it
    const double slip_draw = slip_(rng_);
    auto moved = DriveWithVoStops(c_, world_, *command, slip_draw, turn_error, k, hazcams_, e.vo, e.poses, e.wheel_twin,
                                  data_, render_ms_);
    if (!moved) return std::unexpected(moved.error());
    const double commanded_step_m = std::hypot(command->forward_m, command->left_m);
    if (commanded_step_m > 1e-9)
      data_.slip_pct.push_back(100.0 * (1.0 - *moved)), data_.travelled_m += *moved * commanded_step_m;
    commanded_m_ = commanded_step_m;
    return true;
  }

  DataSet Finish(std::vector<FrameRecord> records) {
    data_.render_ms_per_pair = render_ms_ / data_.stops.size();
    data_.traverse = std::move(records);
    return std::move(data_);
  }

 private:
  int stop() const { return static_cast<int>(data_.stops.size()); }

  const RoverConfig& c_;
  const sim::RoverWorld& world_;
  const NavcamRig& rig_;
  std::optional<HazcamView> hazcams_;
  const sim::Renderer renderer_;
  const Vec3 rock_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> slip_, heading_;
  DataSet data_;
  double commanded_m_ = 0.0, render_ms_ = 0.0, distance_m_ = 0.0;
  sim::RenderOutput buffers_;
  NavcamExposure exposure_;
  SE3 sMr_true_;
  arm::MastAngles angles_;
  core::CahvorCamera left_true_;
  cv::Mat left_, right_;
};

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const std::expected<TraverseStop, core::Error>& r,
                        double track_ms) {
  FrameRecord f;
  f.index = k;
  f.t_s = frame.t_s;
  f.phase = frame.phase;
  f.model = "pose_estimate";
  f.truth = frame.truth;
  f.track_ms = track_ms;
  if (!r) return f;
  f.state = r->vo_failed ? FrameState::kLost : FrameState::kNormal;
  f.tracked = true;
  f.estimate = Estimate::Pose(r->rMo, core::Mat6::Zero());
  ScoreAgainstTruth(f);
  return f;
}

}  // namespace

std::expected<DataSet, core::Error> CollectDataSet(const RoverConfig& c, const sim::RoverWorld& world,
                                                   const NavcamRig& rig) {
  DataSetTraverse traverse(c, world, rig);
  TraverseEstimator estimator = traverse.Start();
  auto records = RunTrackingLoop(traverse, estimator);
  if (!records) return std::unexpected(records.error());
  return traverse.Finish(std::move(*records));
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

}  // namespace homing::scenarios
