#include "homing/scenarios/point_approach.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <random>
#include <utility>

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_conversion.hpp"
#include "homing/core/se3.hpp"
#include "homing/core/stereo.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/tracker/target/point_stereo_tracker.hpp"

namespace homing::scenarios {
namespace {

using core::Mat3;
using core::SE3;
using core::Vec2;
using core::Vec3;

using core::kDeg;

// Rover frame: x forward, y left, z up. Camera frame: x right, y down, z forward.
Mat3 BodyToCamera() {
  Mat3 R;
  R.col(0) = Vec3(0, -1, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(2) = Vec3(1, 0, 0);
  return R;
}

SE3 PlanarMotion(double x, double y, double heading_rad) {
  return SE3(core::ExpSO3(Vec3(0, 0, heading_rad)), Vec3(x, y, 0));
}

struct Mast {
  double pan_rad = 0.0, tilt_rad = 0.0;
};

// The rover point approach as a kind of the one frame loop: at each stop point the mast
// at the predicted target, measure (pixels simulated from the truth, named so), update
// the point-stereo tracker, then decide (core::DecideAtStop), drive with slip and dead
// reckon. Without tracking the target is only predicted from the designation.
class PointApproachKind {
 public:
  PointApproachKind(const PointApproachConfig& c, std::uint64_t seed, bool tracking)
      : c_(c), rng_(seed), tracking_(tracking) {
    camera_.width_px = c.width_px;
    camera_.height_px = c.height_px;
    camera_.fx = camera_.fy = c.FocalPx();
    camera_.cx = (c.width_px - 1) / 2.0;
    camera_.cy = (c.height_px - 1) / 2.0;
    camera_.distortion.k1 = c.radial_k1;
    const double b = c.target_bearing_deg * kDeg;
    target_W_ = Vec3(c.target_range_m * std::cos(b), c.target_range_m * std::sin(b), c.target_height_m);
    params_.step = {c.step_fraction, c.navigator_max_step_m, c.pose_estimator_max_step_m};
    params_.exit = {c.goal_distance_m, c.goal_tolerance_m};
    params_.tracker.max_lost_updates = c.max_lost_updates;
    // Designation: the operator's pixel is the true one; stereo gives the first estimate.
    PointAt(target_W_);
    const auto first = SimulatedPixels();
    std::expected<core::Triangulation, std::string> fix = std::unexpected(std::string("camera model"));
    if (first && cams_)
      fix = core::TriangulatePixels(cams_->first, first->left_px, cams_->second, first->right_px, 0.0);
    target_W_est_ = fix ? wMr_est_ * fix->point : target_W_;
    designation_range_m_ = fix ? fix->range_m : c.target_range_m;
    designation_error_m_ = (target_W_est_ - target_W_).norm();
  }

  tracker::target::PointStereoParams TrackerParams() const {
    tracker::target::PointStereoParams p;
    p.pixel_sigma_px = c_.pixel_noise_px;
    p.distance_tolerance_sigma = c_.distance_tolerance_sigma;
    p.slip_mean = c_.slip_mean;
    p.slip_sigma = c_.slip_sigma;
    p.state = params_.tracker;
    return p;
  }
  double designation_range_m() const { return designation_range_m_; }
  double designation_error_m() const { return designation_error_m_; }
  const core::StopAndTrackParams& params() const { return params_; }

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::target::PointStereoTracker&) {
    PointAt(wMr_est_.Inverse() * target_W_est_);
    AcquiredFrame frame;
    frame.t_s = k;  // one stop per second of mission time
    frame.phase = "approach";
    frame.truth = Truth::Point(wMr_true_.Inverse() * target_W_);
    if (tracking_) frame.stereo_px_simulated_from_truth = SimulatedPixels();
    return frame;
  }

  tracker::target::PointStereoUpdate Track(tracker::target::PointStereoTracker& tracker, const AcquiredFrame& frame) {
    const Vec3 predicted_R = wMr_est_.Inverse() * target_W_est_;
    if (!tracking_) {  // dead reckoning from the designation: the prediction is all there is
      tracker::target::PointStereoUpdate u;
      u.target_found = true;
      u.p_r = predicted_R;
      u.distance_m = predicted_R.head<2>().norm();
      return u;
    }
    std::optional<tracker::target::StereoObservation> observed;
    if (cams_ && frame.stereo_px_simulated_from_truth) {
      observed =
          tracker::target::StereoObservation{{cams_->first}, {cams_->second}, *frame.stereo_px_simulated_from_truth};
    }
    auto u = tracker.Update(observed, predicted_R);
    if (u.target_found) target_W_est_ = wMr_est_ * u.p_r;
    return u;
  }

  std::expected<bool, core::Error> Act(int, tracker::target::PointStereoTracker& tracker,
                                       const tracker::target::PointStereoUpdate& u, const FrameRecord& record) {
    const core::StopDecision d = core::DecideAtStop(params_, u.status, {u.target_found, u.distance_m});
    stops_.push_back({record, TrueDistance(), TargetError(), d.step});
    if (d.outcome) {
      outcome_ = *d.outcome;
      return false;
    }
    Drive(d.step.step_m);
    tracker.Drove(d.step.step_m);
    wMr_est_ = wMr_est_ * odometry_increment_;  // the pose estimate: odometry alone
    return true;
  }

  core::MissionOutcome outcome() const { return outcome_; }
  std::vector<PointApproachCycle>& stops() { return stops_; }
  double TrueDistance() const { return (wMr_true_.Inverse() * target_W_).head<2>().norm(); }
  // Target position error in the rover frame: what the arm or the goal would miss by.
  double TargetError() const {
    return ((wMr_est_.Inverse() * target_W_est_) - (wMr_true_.Inverse() * target_W_)).norm();
  }

 private:
  // Turn to face the estimated target, then drive. Truth slips; odometry does not know.
  void Drive(double step_m) {
    const Vec3 p = wMr_est_.Inverse() * target_W_est_;
    const double turn = std::atan2(p.y(), p.x());
    std::normal_distribution<double> slip(c_.slip_mean, c_.slip_sigma);
    std::normal_distribution<double> heading(0.0, c_.heading_sigma_deg * kDeg);
    const double actual = step_m * std::clamp(1.0 - slip(rng_), 0.0, 1.0);
    const double actual_turn = turn + heading(rng_);
    wMr_true_ = wMr_true_ * PlanarMotion(0, 0, actual_turn) * PlanarMotion(actual, 0, 0);
    odometry_increment_ = PlanarMotion(0, 0, turn) * PlanarMotion(step_m, 0, 0);
  }

  // Simple (aligned) pointing: the mast head looks at the point; the stop's CAHVOR pair.
  void PointAt(const Vec3& p_R) {
    mast_.pan_rad = std::atan2(p_R.y(), p_R.x());
    mast_.tilt_rad = std::atan2(c_.mast_height_m - p_R.z(), p_R.head<2>().norm());
    auto left = core::PinholeToCahvor(camera_, RoverToCamera(+1.0));
    auto right = core::PinholeToCahvor(camera_, RoverToCamera(-1.0));
    cams_.reset();
    if (left && right) cams_.emplace(std::move(*left), std::move(*right));
  }

  SE3 RoverToCamera(double side) const {
    const SE3 rMhead(core::ExpSO3(Vec3(0, 0, mast_.pan_rad)) * core::ExpSO3(Vec3(0, mast_.tilt_rad, 0)),
                     Vec3(0, 0, c_.mast_height_m));
    return rMhead * SE3(BodyToCamera(), Vec3(0, side * c_.baseline_m / 2.0, 0));
  }

  // Simulated from the truth: the true target projected through the exact cameras, plus
  // pixel noise; nothing when it leaves either image.
  std::optional<tracker::target::StereoPixels> SimulatedPixels() {
    if (!cams_) return std::nullopt;
    const Vec3 target_R = wMr_true_.Inverse() * target_W_;
    std::normal_distribution<double> noise(0.0, c_.pixel_noise_px);
    Vec2 px[2];
    const core::CahvorCamera* cams[2] = {&cams_->first, &cams_->second};
    for (int i = 0; i < 2; ++i) {
      const auto proj = cams[i]->Project(target_R);
      if (!proj) return std::nullopt;
      px[i] = proj->pixel + Vec2(noise(rng_), noise(rng_));
      if (!camera_.InImage(px[i])) return std::nullopt;
    }
    return tracker::target::StereoPixels{px[0], px[1]};
  }

  PointApproachConfig c_;
  core::StopAndTrackParams params_;
  std::mt19937_64 rng_;
  bool tracking_;
  core::PinholeCamera camera_;
  std::optional<std::pair<core::CahvorCamera, core::CahvorCamera>> cams_;  // this stop's stereo pair
  Vec3 target_W_, target_W_est_;
  SE3 wMr_true_, wMr_est_, odometry_increment_;
  Mast mast_;
  double designation_range_m_ = 0.0;
  double designation_error_m_ = 0.0;
  core::MissionOutcome outcome_ = core::MissionOutcome::kCycleLimit;
  std::vector<PointApproachCycle> stops_;
};

struct Stats {
  double mean = 0, rms = 0, max = 0, p997 = 0;
};
Stats Summarise(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) {
    s.mean += x;
    s.rms += x * x;
    s.max = std::max(s.max, x);
  }
  s.mean /= v.size();
  s.rms = std::sqrt(s.rms / v.size());
  std::sort(v.begin(), v.end());
  s.p997 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.997 * v.size())) - 1)];
  return s;
}

nlohmann::json ToJson(const Stats& s) { return {{"mean", s.mean}, {"rms", s.rms}, {"max", s.max}, {"p99_7", s.p997}}; }

}  // namespace

std::expected<void, core::InputError> PointApproachConfig::Validate() const {
  auto positive = [](const char* name, double v) -> std::expected<void, core::InputError> {
    if (!(v > 0.0 && std::isfinite(v)))
      return std::unexpected(core::FieldError(name, fmt::format("must be positive (got {})", v)));
    return {};
  };
  for (auto [n, v] : {std::pair{"camera.focal_length_m", focal_length_m},
                      {"camera.pixel_size_m", pixel_size_m},
                      {"camera.baseline_m", baseline_m},
                      {"camera.mast_height_m", mast_height_m},
                      {"target.range_m", target_range_m},
                      {"approach.navigator_max_step_m", navigator_max_step_m},
                      {"approach.pose_estimator_max_step_m", pose_estimator_max_step_m},
                      {"tracker.distance_tolerance_sigma", distance_tolerance_sigma}}) {
    if (auto ok = positive(n, v); !ok) return ok;
  }
  if (width_px < 16 || height_px < 16)
    return std::unexpected(core::FieldError(
        "camera.width_px", fmt::format("and height_px must be >= 16 (got {}x{})", width_px, height_px)));
  if (!(pixel_noise_px >= 0.0))
    return std::unexpected(
        core::FieldError("camera.pixel_noise_px", fmt::format("must be >= 0 (got {})", pixel_noise_px)));
  if (monte_carlo_runs < 1)
    return std::unexpected(
        core::FieldError("monte_carlo_runs", fmt::format("must be >= 1 (got {})", monte_carlo_runs)));
  if (!(goal_distance_m > 0.0 && goal_distance_m < target_range_m)) {
    return std::unexpected(core::FieldError("approach.goal_distance_m",
                                            fmt::format("must be in (0, target.range_m) (got {})", goal_distance_m)));
  }
  if (!(slip_mean >= 0.0 && slip_mean < 1.0))
    return std::unexpected(
        core::FieldError("odometry.slip_mean", fmt::format("must be in [0, 1) (got {})", slip_mean)));
  if (!(slip_sigma >= 0.0))
    return std::unexpected(core::FieldError("odometry.slip_sigma", fmt::format("must be >= 0 (got {})", slip_sigma)));
  if (!(heading_sigma_deg >= 0.0))
    return std::unexpected(
        core::FieldError("odometry.heading_sigma_deg", fmt::format("must be >= 0 (got {})", heading_sigma_deg)));
  core::StopAndTrackParams p;
  p.step = {step_fraction, navigator_max_step_m, pose_estimator_max_step_m};
  p.exit = {goal_distance_m, goal_tolerance_m};
  p.tracker.max_lost_updates = max_lost_updates;
  if (auto ok = p.Validate(); !ok) return std::unexpected(ok.error());  // the approach and tracker fields it names
  return {};
}

PointApproachRun RunPointApproach(const PointApproachConfig& config, std::uint64_t seed, bool tracking) {
  PointApproachKind kind(config, seed, tracking);
  tracker::target::PointStereoTracker tracker(kind.TrackerParams(), kind.designation_range_m());
  // The kind never fails (its measurements are simulated); a loop error would be internal.
  const auto records = RunTrackingLoop(kind, tracker, kind.params().max_cycles);
  PointApproachRun run;
  run.seed = seed;
  run.tracking = tracking;
  run.outcome = records ? kind.outcome() : core::MissionOutcome::kCycleLimit;
  run.stops = static_cast<int>(kind.stops().size());
  run.designation_error_m = kind.designation_error_m();
  run.final_distance_m = kind.TrueDistance();
  run.final_target_error_m = kind.TargetError();
  run.cycles = std::move(kind.stops());
  return run;
}

PointApproachRuns RunPointApproachRuns(const PointApproachConfig& config) {
  PointApproachRuns out{config, {}, {}};
  ExpectTasks(config.monte_carlo_runs);
  for (int i = 0; i < config.monte_carlo_runs && !StopRequested(); ++i) {
    const std::uint64_t seed = config.seed + static_cast<std::uint64_t>(i);
    auto tracked = RunPointApproach(config, seed, true);
    auto untracked = RunPointApproach(config, seed, false);
    if (StopRequested()) break;  // cut short by the stop: not a whole run, dropped
    out.tracked.push_back(std::move(tracked));
    out.untracked.push_back(std::move(untracked));
    CountTask();
  }
  return out;
}

std::string PointApproachSummaryJson(const PointApproachRuns& result) {
  const PointApproachConfig& c = result.config;
  const core::ApproachErrorBudget budget =
      core::ComputeApproachErrorBudget(c.baseline_m, c.FocalPx(), c.target_range_m, c.goal_distance_m, 1.0, 0.02);
  auto collect = [](const std::vector<PointApproachRun>& runs, auto field) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(field(r));
    return v;
  };
  auto reached = [](const std::vector<PointApproachRun>& runs) {
    return std::count_if(runs.begin(), runs.end(),
                         [](const PointApproachRun& r) { return r.outcome == core::MissionOutcome::kReachedGoal; });
  };
  nlohmann::json j;
  j["kind"] = "point_approach";
  j["name"] = c.name;
  j["runs"] = c.monte_carlo_runs;
  j["seed"] = c.seed;
  j["seed001_table1_budget_3sigma_m"] = {{"designation", budget.designation_error_m},
                                         {"no_tracking", budget.no_tracking_error_m},
                                         {"tracking_1px_drift", budget.TrackingError(1.0)},
                                         {"tracking_10px_drift", budget.TrackingError(10.0)}};
  j["designation_error_m"] =
      ToJson(Summarise(collect(result.tracked, [](const auto& r) { return r.designation_error_m; })));
  for (auto [key, runs] : {std::pair{"tracking", &result.tracked}, {"no_tracking", &result.untracked}}) {
    j[key] = {
        {"reached_goal", reached(*runs)},
        {"stops", ToJson(Summarise(collect(*runs, [](const auto& r) { return double(r.stops); })))},
        {"final_target_error_m",
         ToJson(Summarise(collect(*runs, [](const auto& r) { return r.final_target_error_m; })))},
        {"final_distance_m", ToJson(Summarise(collect(*runs, [](const auto& r) { return r.final_distance_m; })))}};
  }
  const double tracked_rms = j["tracking"]["final_target_error_m"]["rms"];
  const double untracked_rms = j["no_tracking"]["final_target_error_m"]["rms"];
  j["improvement_factor"] = tracked_rms > 0 ? untracked_rms / tracked_rms : 0.0;
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WritePointApproachOutputs(const PointApproachRuns& result,
                                                           const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "summary.json", PointApproachSummaryJson(result)); !ok) return ok;
  std::string runs = "seed,tracking,outcome,stops,designation_error_m,final_distance_m,final_target_error_m\n";
  for (const auto* list : {&result.tracked, &result.untracked}) {
    for (const auto& r : *list) {
      runs += fmt::format("{},{},{},{},{:.6f},{:.6f},{:.6f}\n", r.seed, r.tracking ? 1 : 0, core::ToString(r.outcome),
                          r.stops, r.designation_error_m, r.final_distance_m, r.final_target_error_m);
    }
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "runs.csv", runs); !ok) return ok;
  std::string frames = FrameCsvHeader() + ",true_distance_m,target_error_m,step_m,step_limited_by\n";
  if (!result.tracked.empty()) {
    for (const auto& cy : result.tracked.front().cycles) {
      frames +=
          FrameCsvColumns(cy.record) + fmt::format(",{:.6f},{:.6f},{:.6f},{}\n", cy.true_distance_m, cy.target_error_m,
                                                   cy.step.step_m, core::ToString(cy.step.limited_by));
    }
  }
  return core::WriteFileAtomically(out_dir / "frames.csv", frames);
}

}  // namespace homing::scenarios
