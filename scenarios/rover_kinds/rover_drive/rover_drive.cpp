#include "homing/scenarios/rover_drive.hpp"

#include <fmt/format.h>

#include <tbb/parallel_for.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"
#include "homing/scenarios/navcam_rig.hpp"
#include "homing/scenarios/rover_data_set.hpp"
#include "homing/scenarios/rover_products.hpp"
#include "homing/scenarios/run_progress.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec2;
using core::Vec3;
using tracker::target::VisualTargetTracker;
using tracker::target::VisualTargetUpdate;

// What every run of the run shares (read-only, so runs may go in parallel).
struct DriveWorld {
  const RoverDriveConfig& c;
  const sim::RoverWorld& world;
  const NavcamRig& rig;
};

// The run's start: at start_distance_m from the rock's centre at a bearing drawn in
// [-start_bearing_deg, +start_bearing_deg], facing it to within 2 deg (1 sigma).
PlanarPose StartOfRun(const DriveWorld& w, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> bearing(-w.c.start_bearing_deg, w.c.start_bearing_deg);
  std::normal_distribution<double> aim(0.0, 2.0);
  const double b = bearing(rng) * core::kDeg;
  const Vec3 rock = w.world.RockCentre(w.c.base.target_rock);
  const double d = w.c.base.start_distance_m;
  return {rock.x() - d * std::cos(b), rock.y() - d * std::sin(b), b + aim(rng) * core::kDeg};
}

// The scientist's pick in the first left image: a random pixel on the central part of the
// rock's face whose whole template lies on the rock (seed 001's operating guideline). The
// simulator's ray casts place it and give its truth (scenario input and scoring only).
struct Pick {
  Vec2 px = Vec2::Zero();
  Vec3 p_true = Vec3::Zero();
};
std::optional<Pick> PickOnFace(const DriveWorld& w, const core::CahvorCamera& left_true, double distance_m,
                               std::mt19937_64& rng) {
  const int rock = w.c.base.target_rock;
  const auto centre = left_true.Project(w.world.RockCentre(rock));
  if (!centre) return std::nullopt;
  const double radius_px = w.c.base.navcam.FocalPx() * w.c.base.world.rocks[rock].rock.radii_m.y() / distance_m;
  const double h = 0.5 * w.c.base.trackers.front().params.template_px + 2.0;
  std::vector<Pick> valid;
  for (double u = -0.5; u <= 0.5; u += 0.05) {
    for (double v = -0.15; v <= 0.25; v += 0.05) {
      const Vec2 px = centre->pixel + radius_px * Vec2(u, v);
      auto p = OnRock(w.world, left_true, rock, px);
      for (const Vec2& d : {Vec2(h, h), Vec2(-h, h), Vec2(h, -h), Vec2(-h, -h)})
        p = p && OnRock(w.world, left_true, rock, px + d) ? p : std::nullopt;
      if (p) valid.push_back({px, *p});
    }
  }
  if (valid.empty()) return std::nullopt;
  return valid[std::uniform_int_distribution<std::size_t>(0, valid.size() - 1)(rng)];
}

// Turn to face the target's estimate (p_r in the rover frame), then drive step_m: the
// truth with slip and a heading error, the estimate as commanded.
void DriveToward(const DriveWorld& w, const Vec3& p_r, double step_m, std::mt19937_64& rng, RoverPoses& poses) {
  std::normal_distribution<double> slip(w.c.base.slip_mean, w.c.base.slip_sigma);
  std::normal_distribution<double> heading(0.0, w.c.base.heading_sigma_deg * core::kDeg);
  const double turn_error = heading(rng);
  const bool imu = w.c.base.pose_estimator != RoverConfig::PoseEstimator::kWheels;
  ExecuteCommand(w.world, {0.0, 0.0, std::atan2(p_r.y(), p_r.x())}, 0.0, turn_error, poses, imu);
  ExecuteCommand(w.world, {step_m, 0.0, 0.0}, slip(rng), 0.0, poses, imu);
}

core::StopAndTrackParams LoopParams(const RoverDriveConfig& c) {
  core::StopAndTrackParams p;
  p.step = {c.step_fraction, c.navigator_max_step_m, std::numeric_limits<double>::infinity()};
  p.exit = {c.goal_distance_m, c.goal_tolerance_m};
  p.tracker = c.base.trackers.front().params.point.state;
  p.max_cycles = c.max_stops;
  return p;
}

// The dead-reckoned twin's "tracker": the designated point in the site frame, never updated.
struct DeadReckoner {
  Vec3 target_s;
};

// The drive as a kind of the one frame loop: Acquire points the mast at the tracker's
// target through the pose estimate and renders the pair from the truth; Track updates
// the tracker; Act decides (core::DecideAtStop) from the tracked target and drives.
class DriveKind {
 public:
  DriveKind(const DriveWorld& w, RoverPoses poses, std::uint64_t seed, const Vec3& p_true, RoverDriveRun& run)
      : w_(w),
        renderer_(core::Camera(w.rig.pinhole()), {.supersampling = w.c.base.navcam.supersampling}),
        hazcams_(MakeHazcams(w.c.base)),
        params_(LoopParams(w.c)),
        poses_(poses),
        rng_(seed * 1000003 + 17),
        seed_(seed),
        p_true_(p_true),
        run_(run) {}

  // The stop's pair with the mast pointed at target_s (where the pointing has no solution
  // the mast holds its last angles, as a flight mast would), and the true left model.
  std::expected<std::pair<tracker::target::StereoStop, core::CahvorCamera>, core::Error> Take(const Vec3& target_s,
                                                                                              int k) {
    if (const auto angles = w_.rig.Point(poses_.sMr_est, target_s)) angles_ = *angles;
    auto truth = w_.rig.Models(poses_.TrueSMr(w_.world), angles_);
    if (!truth) return std::unexpected(core::Error::Internal("camera models: " + truth.error()));
    const auto t0 = std::chrono::steady_clock::now();
    auto [left, right] = w_.rig.Render(renderer_, w_.world, w_.world.lighting(), poses_.TrueSMr(w_.world), angles_,
                                       seed_, k, buffers_, exposure_);
    render_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(), ++pairs_;
    if (w_.c.base.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry) {
      auto frame =
          VoFrame(w_.c.base, w_.rig, hazcams_, angles_, left, right, w_.world, poses_.TrueSMr(w_.world), k, render_ms_);
      if (!frame) return std::unexpected(frame.error());
      if (auto ok = StepVisualOdometry(w_.c.base, *frame, k, vo_, poses_, vo_log_); !ok)
        return std::unexpected(ok.error());
      run_.vo_steps = vo_log_.steps, run_.vo_converged = vo_log_.converged;
    }
    auto models = w_.rig.Models(poses_.sMr_est, angles_);  // the tracker's prediction: the pose estimate's
    if (!models) return std::unexpected(core::Error::Internal("camera models: " + models.error()));
    return std::pair{tracker::target::StereoStop{left, right, {models->first}, {models->second}}, truth->first};
  }

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, VisualTargetTracker& t) {
    if (k >= w_.c.max_stops) return std::nullopt;
    auto taken = Take(t.target_s(), k + 1);
    if (!taken) return std::unexpected(taken.error());
    stop_ = std::move(taken->first), left_true_ = std::move(taken->second);
    AcquiredFrame f;
    f.image = stop_.left;
    f.t_s = k + 1;
    f.phase = "approach";
    f.truth = Truth::Point(core::PlacedCamera{left_true_}.InCamera(p_true_));
    return f;
  }
  VisualTargetUpdate Track(VisualTargetTracker& t, const AcquiredFrame&) { return t.Update(stop_); }

  std::expected<bool, core::Error> Act(int, VisualTargetTracker& t, const VisualTargetUpdate& u,
                                       const FrameRecord& record) {
    const Vec3 p_r = poses_.sMr_est.Inverse() * u.p_s;
    const double distance_m = p_r.head<2>().norm();
    const core::StopDecision d = core::DecideAtStop(params_, u.status, {u.target_found, distance_m});
    RoverDriveStop s;
    s.record = record, s.update = u;
    const auto px = left_true_.Project(p_true_);
    if (px) s.truth_px = px->pixel;
    s.true_distance_m = TrueDistance(), s.estimated_distance_m = distance_m;
    s.target_error_cm = 100.0 * (p_r - poses_.TrueSMr(w_.world).Inverse() * p_true_).norm();
    s.step = d.step;
    run_.stops.push_back(s);
    subframes_.push_back(Subframe(stop_.left, u.left_px));
    run_.final_left = stop_.left;
    if (d.outcome) {
      run_.outcome = *d.outcome;
      return false;
    }
    Step(p_r, d.step.step_m);
    t.Drove(d.step.step_m);
    return true;
  }

  // The untracked twin's drive, on the same loop: no image after the designation (nothing
  // is rendered), the goal where the designation put it, carried by the pose estimate.
  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, const DeadReckoner&) {
    if (k >= w_.c.max_stops) return std::nullopt;
    AcquiredFrame f;
    f.phase = "approach";
    return f;
  }
  DeadReckonedPoint Track(const DeadReckoner& d, const AcquiredFrame&) {
    return {poses_.sMr_est.Inverse() * d.target_s};
  }
  std::expected<bool, core::Error> Act(int, const DeadReckoner&, const DeadReckonedPoint& e,
                                       const FrameRecord& record) {
    const core::StopDecision d = core::DecideAtStop(params_, {}, {true, e.p_r.head<2>().norm()});
    RoverDriveStop s;
    s.record = record;
    s.true_distance_m = TrueDistance(), s.estimated_distance_m = e.p_r.head<2>().norm();
    s.target_error_cm = 100.0 * (e.p_r - poses_.TrueSMr(w_.world).Inverse() * p_true_).norm();
    s.step = d.step;
    run_.stops.push_back(s);
    if (d.outcome) {
      run_.outcome = *d.outcome;
      return false;
    }
    Step(e.p_r, d.step.step_m);
    return true;
  }

  void Step(const Vec3& p_r, double step_m) {
    const Vec3 before = poses_.TrueSMr(w_.world).translation();
    DriveToward(w_, p_r, step_m, rng_, poses_);
    run_.travelled_m += (poses_.TrueSMr(w_.world).translation() - before).head<2>().norm();
  }
  double TrueDistance() const { return (poses_.TrueSMr(w_.world).Inverse() * p_true_).head<2>().norm(); }
  const RoverPoses& poses() const { return poses_; }
  void SetTargetTruth(const Vec3& p_true) { p_true_ = p_true; }  // scoring only
  const std::vector<cv::Mat>& subframes() const { return subframes_; }
  double render_ms() const { return pairs_ > 0 ? render_ms_ / pairs_ : 0.0; }

 private:
  const DriveWorld& w_;
  sim::Renderer renderer_;
  sim::RenderOutput buffers_;
  NavcamExposure exposure_;
  arm::MastAngles angles_;
  std::optional<HazcamView> hazcams_;  // VO's pair when it runs on the hazcams
  core::StopAndTrackParams params_;
  RoverPoses poses_;
  std::mt19937_64 rng_;
  std::uint64_t seed_;
  Vec3 p_true_;
  RoverDriveRun& run_;
  tracker::target::StereoStop stop_;
  core::CahvorCamera left_true_;
  std::vector<cv::Mat> subframes_;
  double render_ms_ = 0.0;
  int pairs_ = 0;
  VoTrack vo_;
  VoLog vo_log_;
};

// The scores at the end of a run (truth for scoring only).
void ScoreRun(const DriveWorld& w, const DriveKind& kind, const Vec3& p_true, RoverDriveRun& run) {
  run.final_distance_m = kind.TrueDistance();
  const SE3 sMr_true = kind.poses().TrueSMr(w.world);
  run.odometry_drift_pct =
      run.travelled_m > 0
          ? 100.0 * (kind.poses().sMr_est.translation() - sMr_true.translation()).head<2>().norm() / run.travelled_m
          : 0.0;
  if (run.stops.empty()) return;
  const RoverDriveStop& last = run.stops.back();
  run.final_target_error_cm = last.target_error_cm;
  if (last.truth_px.x() >= 0) {
    const double range_m = (p_true - sMr_true.translation()).norm();
    run.final_error_px = (last.update.left_px - last.truth_px).norm();
    run.final_error_surface_cm = 100.0 * run.final_error_px * range_m / w.c.base.navcam.FocalPx();
  }
  // Seed 000's criterion, for a tracker's runs (the dead-reckoned twin tracks nothing).
  run.tracked = !run.dead_reckoning && run.outcome == core::MissionOutcome::kReachedGoal &&
                last.update.status.state != core::TrackerState::kFailed && run.final_error_surface_cm <= 1.0;
}

// One Monte-Carlo run of configuration `tracker` (index into base.trackers; -1: none),
// from the run's start and designation; the same draws for every configuration.
RoverDriveRun DriveRun(const DriveWorld& w, int tracker, int index, double& render_ms) {
  RoverDriveRun run;
  run.tracker = tracker >= 0 ? w.c.base.trackers[tracker].name : "none";
  run.dead_reckoning = tracker < 0;
  run.run = index, run.seed = w.c.base.seed + static_cast<std::uint64_t>(index);
  std::mt19937_64 rng(run.seed * 7919 + 3);
  const RoverPoses start = RoverPoses::Start(w.world, StartOfRun(w, rng));
  // One kind for the designation pair and the drive: one renderer's precomputed rays, and
  // the exposure carried on from the designation; its target truth is set once picked.
  DriveKind kind(w, start, run.seed, Vec3::Zero(), run);
  auto taken = kind.Take(w.world.RockCentre(w.c.base.target_rock), 0);
  if (!taken) {
    run.failure = taken.error().ToString();
    return run;
  }
  const auto& [stop0, left_true0] = *taken;
  const double rock_distance_m =
      (w.world.RockCentre(w.c.base.target_rock) - start.sMr_est.translation()).head<2>().norm();
  const auto pick = PickOnFace(w, left_true0, rock_distance_m, rng);
  if (!pick) {
    run.failure = "no pixel on the rock's face takes a whole template";
    return run;
  }
  run.designated_px = pick->px;
  const auto& params = w.c.base.trackers[std::max(tracker, 0)].params;
  auto t = VisualTargetTracker::Designate(stop0, pick->px, params);
  if (!t) {
    run.failure = "designation: " + t.error();
    return run;
  }
  run.designation_range_m = (t->target_s() - stop0.left_s.Center()).norm();
  run.designation_error_cm = 100.0 * (t->target_s() - pick->p_true).norm();
  kind.SetTargetTruth(pick->p_true);
  run.first_left = stop0.left;
  if (tracker < 0) {
    DeadReckoner reckoner{t->target_s()};
    if (auto loop = RunTrackingLoop(kind, reckoner, w.c.max_stops); !loop) run.failure = loop.error().ToString();
  } else {
    // The first step from the designation, then stop and track.
    const Vec3 p_r = start.sMr_est.Inverse() * t->target_s();
    const auto d = core::DecideAtStop(LoopParams(w.c), t->status(), {true, p_r.head<2>().norm()});
    kind.Step(p_r, d.step.step_m);
    t->Drove(d.step.step_m);
    if (auto loop = RunTrackingLoop(kind, *t, w.c.max_stops); !loop) run.failure = loop.error().ToString();
    if (index == 0) run.subframe_strip = SubframeStrip(kind.subframes(), params.template_px);
  }
  ScoreRun(w, kind, pick->p_true, run);
  render_ms = kind.render_ms();
  if (index != 0) run.first_left.release(), run.final_left.release();
  return run;
}

// Runs of configuration `tracker` (index into base.trackers; -1: dead reckoning).
RoverDriveRow Row(const RoverDriveConfig& c, int tracker, const std::vector<RoverDriveRun>& runs) {
  RoverDriveRow row;
  row.dead_reckoning = tracker < 0;
  row.tracker = row.dead_reckoning ? "none" : c.base.trackers[tracker].name;
  row.goal = !row.dead_reckoning && row.tracker == c.base.goal_tracker;
  int updates = 0;
  for (const auto& r : runs) {
    if (r.dead_reckoning != row.dead_reckoning || r.tracker != row.tracker || !r.failure.empty()) continue;
    ++row.runs;
    row.reached_goal += r.outcome == core::MissionOutcome::kReachedGoal ? 1 : 0;
    row.tracked += r.tracked ? 1 : 0;
    row.error_cm_rms += r.final_target_error_cm * r.final_target_error_cm;
    row.error_cm_max = std::max(row.error_cm_max, r.final_target_error_cm);
    row.stops_mean += static_cast<double>(r.stops.size());
    for (const auto& s : r.stops) row.ms_per_update_mean += s.record.track_ms, ++updates;
  }
  if (row.runs > 0) row.error_cm_rms = std::sqrt(row.error_cm_rms / row.runs), row.stops_mean /= row.runs;
  if (updates > 0) row.ms_per_update_mean /= updates;
  row.error_cm_3sigma = 3.0 * row.error_cm_rms;
  return row;
}

}  // namespace

std::expected<void, core::InputError> RoverDriveConfig::Validate() const {
  if (auto ok = base.Validate(); !ok) return ok;
  if (runs < 1 || runs > 1000)
    return std::unexpected(core::FieldError("drive.runs", fmt::format("must be in [1, 1000] (got {})", runs)));
  if (!(start_bearing_deg >= 0.0 && start_bearing_deg <= 60.0))
    return std::unexpected(
        core::FieldError("drive.start_bearing_deg", fmt::format("must be in [0, 60] (got {})", start_bearing_deg)));
  if (!(goal_distance_m > 0.5 && goal_distance_m < base.start_distance_m - 0.5)) {
    return std::unexpected(
        core::FieldError("drive.goal_distance_m",
                         fmt::format("must be in (0.5, motion.start_distance_m - 0.5) (got {})", goal_distance_m)));
  }
  if (max_stops < 1 || max_stops > 400)
    return std::unexpected(core::FieldError("drive.max_stops", fmt::format("must be in [1, 400] (got {})", max_stops)));
  core::StopAndTrackParams p = LoopParams(*this);
  if (auto ok = p.Validate(); !ok) return std::unexpected(core::Within("drive", ok.error()));
  return {};
}

std::expected<RoverDriveRuns, core::Error> RunRoverDrive(const RoverDriveConfig& config) {
  RoverDriveConfig c = config;
  if (c.base.trackers.empty()) c.base.trackers = {FlownTracker()};
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  auto world = sim::RoverWorld::Create(c.base.world);
  if (!world) return std::unexpected(core::Error::BadInput("world: " + world.error()));
  const NavcamRig rig(c.base.navcam);
  const DriveWorld w{c, *world, rig};
  const int configurations = static_cast<int>(c.base.trackers.size()) + 1;
  RoverDriveRuns out;
  out.config = c;
  out.runs.resize(static_cast<std::size_t>(configurations * c.runs));
  std::vector<double> render_ms(out.runs.size(), 0.0);
  std::vector<char> ran(out.runs.size(), 0);
  ExpectTasks(static_cast<std::int64_t>(out.runs.size()));
  tbb::parallel_for(std::size_t{0}, out.runs.size(), [&](std::size_t j) {
    if (StopRequested()) return;  // Ctrl-C: the drives done so far are the result
    const int tracker = static_cast<int>(j) / c.runs, index = static_cast<int>(j) % c.runs;
    out.runs[j] = DriveRun(w, tracker == configurations - 1 ? -1 : tracker, index, render_ms[j]);
    if (StopRequested()) return;  // cut short by the stop: not a whole drive, dropped
    ran[j] = 1;
    CountTask();
  });
  for (std::size_t j = out.runs.size(); j-- > 0;) {
    if (ran[j]) continue;
    out.runs.erase(out.runs.begin() + static_cast<std::ptrdiff_t>(j));
    render_ms.erase(render_ms.begin() + static_cast<std::ptrdiff_t>(j));
  }
  int rendered = 0, designated = 0;
  for (std::size_t j = 0; j < out.runs.size(); ++j) {
    const auto& r = out.runs[j];
    if (render_ms[j] > 0 && !r.dead_reckoning) out.render_ms_per_pair += render_ms[j], ++rendered;
    out.vo_steps += r.vo_steps, out.vo_converged += r.vo_converged;
    if (!r.dead_reckoning || !r.failure.empty()) continue;
    out.designation_error_cm_rms += r.designation_error_cm * r.designation_error_cm, ++designated;
    out.odometry_drift_pct_mean += r.odometry_drift_pct;
  }
  if (rendered > 0) out.render_ms_per_pair /= rendered;
  if (designated > 0) {
    out.designation_error_cm_rms = std::sqrt(out.designation_error_cm_rms / designated);
    out.odometry_drift_pct_mean /= designated;
  }
  out.designation_error_cm_3sigma = 3.0 * out.designation_error_cm_rms;
  out.budget = core::ComputeApproachErrorBudget(c.base.navcam.baseline_m, c.base.navcam.FocalPx(),
                                                c.base.start_distance_m, c.goal_distance_m, 1.0, 0.02);
  for (int t = 0; t < static_cast<int>(c.base.trackers.size()); ++t) out.table.push_back(Row(c, t, out.runs));
  out.table.push_back(Row(c, -1, out.runs));
  return out;
}

}  // namespace homing::scenarios
