#include "homing/scenarios/rover_slopes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/run_summary.hpp"

namespace homing::scenarios {
namespace {

// Why a configuration failed a trial: the first untracked target's loss or drift.
std::string FailureReason(const RoverTargetRun& r) {
  if (!r.designation_error.empty()) return "designation: " + r.designation_error;
  if (r.failed) {
    const auto lost = std::find_if(r.updates.rbegin(), r.updates.rend(), [](const auto& u) { return !u.loss.empty(); });
    return fmt::format("target {} FAILED: {}", r.target, lost == r.updates.rend() ? "?" : lost->loss);
  }
  return fmt::format("target {} drifted {:.2f} cm", r.target, r.final_error_cm);
}

SlopeTrialResult Score(const SlopeTerrain& t, int trial, const RoverRun& run) {
  SlopeTrialResult out;
  out.terrain = t.type, out.trial = trial;
  out.slip_pct_mean = run.slip_pct_mean, out.slip_pct_max = run.slip_pct_max;
  out.wheel_drift_pct = run.wheel_drift_pct;
  out.estimate_drift_pct = run.odometry_drift_pct;
  out.vo_steps = run.vo_steps, out.vo_converged = run.vo_converged, out.vo_failures = run.vo_failures;
  for (const auto& cfg : run.config.trackers) {
    SlopeTrialResult::PerTracker p;
    p.tracker = cfg.name;
    for (const auto& r : run.runs) {
      if (r.tracker != cfg.name || r.skip != run.config.skips.front() || r.boundary) continue;
      ++p.targets;
      p.tracked += r.tracked ? 1 : 0;
      if (!r.tracked && p.reason.empty()) p.reason = FailureReason(r);
    }
    out.trackers.push_back(p);
  }
  return out;
}

std::vector<SlopeRow> Table(const RoverSlopesRun& run) {
  std::vector<SlopeRow> rows;
  for (const auto& t : run.config.terrains) {
    for (const auto& cfg : run.config.base.trackers) {
      SlopeRow row;
      row.terrain = t.type, row.tracker = cfg.name, row.goal = cfg.name == run.config.base.goal_tracker;
      for (const auto& trial : run.trials) {
        if (trial.terrain != t.type) continue;
        if (!trial.not_run.empty()) {
          ++row.not_run;
          row.reasons.push_back(fmt::format("trial {} not run: {}", trial.trial, trial.not_run));
          continue;
        }
        ++row.trials;
        row.slip_pct_mean += trial.slip_pct_mean;
        row.slip_pct_max = std::max(row.slip_pct_max, trial.slip_pct_max);
        row.wheel_drift_pct_mean += trial.wheel_drift_pct;
        for (const auto& p : trial.trackers) {
          if (p.tracker != cfg.name || p.reason.empty()) continue;
          ++row.failures;
          row.reasons.push_back(fmt::format("trial {}: {}", trial.trial, p.reason));
        }
      }
      if (row.trials > 0) row.slip_pct_mean /= row.trials, row.wheel_drift_pct_mean /= row.trials;
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace

std::expected<void, core::InputError> RoverSlopesConfig::Validate() const {
  if (terrains.empty()) return std::unexpected(core::FieldError("terrains", "must not be empty"));
  for (const auto& t : terrains) {
    if (t.trials < 1 || t.trials > 50)
      return std::unexpected(core::FieldError("terrains", fmt::format("trials in [1, 50] (got {})", t.trials)));
    if (!(t.slip_mean >= 0.0 && t.slip_mean <= 1.0) || !(t.slip_sigma >= 0.0 && t.slip_sigma < 0.5))
      return std::unexpected(core::FieldError("terrains", "slip_mean in [0, 1], slip_sigma in [0, 0.5)"));
  }
  if (base.motion != RoverMotion::kStraight)
    return std::unexpected(core::FieldError("motion.type", "must be straight"));
  return base.Validate();
}

std::expected<RoverSlopesRun, core::Error> RunRoverSlopes(const RoverSlopesConfig& config) {
  RoverSlopesRun out;
  out.config = config;
  if (out.config.base.trackers.empty()) out.config.base.trackers = DefaultRoverTrackers();
  if (auto ok = out.config.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  std::int64_t trials = 0;
  for (const SlopeTerrain& t : out.config.terrains) trials += t.trials;
  ExpectTasks(trials);
  for (std::size_t i = 0; i < out.config.terrains.size(); ++i) {
    const SlopeTerrain& t = out.config.terrains[i];
    for (int trial = 0; trial < t.trials && !StopRequested(); ++trial) {
      RoverConfig c = out.config.base;
      c.name = fmt::format("{}_{}_{}", config.name, models::ToString(t.type), trial);
      c.world.terrain.type = t.type, c.world.terrain.slope_deg = t.slope_deg;
      c.world.terrain.seed = config.base.world.terrain.seed + 17 * trial;
      c.seed = config.base.seed + 1000 * i + trial;
      c.slip_mean = t.slip_mean, c.slip_sigma = t.slip_sigma;
      c.skips = {c.skips.front()};
      auto run = RunRover(c);
      if (StopRequested()) break;  // cut short by the stop: not a whole trial, dropped
      if (!run && run.error().kind != core::ErrorKind::kBadInput) return std::unexpected(run.error());
      if (!run) {  // e.g. the targets do not fit on this terrain's view: the others still run
        SlopeTrialResult skipped;
        skipped.terrain = t.type, skipped.trial = trial, skipped.not_run = run.error().ToString();
        out.trials.push_back(skipped);
        continue;
      }
      out.trials.push_back(Score(t, trial, *run));
      CountTask();
    }
  }
  out.table = Table(out);
  return out;
}

std::string RoverSlopesSummaryJson(const RoverSlopesRun& run) {
  nlohmann::json j;
  j["kind"] = "rover_slopes";
  j["name"] = run.config.name;
  j["failure_note"] = "a configuration fails a trial when any target is not tracked (FAILED, or > 1 cm off)";
  j["table"] = nlohmann::json::array();
  for (const auto& r : run.table) {
    j["table"].push_back({{"terrain", models::ToString(r.terrain)},
                          {"tracker", r.tracker},
                          {"trials", r.trials},
                          {"failures", r.failures},
                          {"not_run", r.not_run},
                          {"reasons", r.reasons},
                          {"slip_pct_mean", r.slip_pct_mean},
                          {"slip_pct_max", r.slip_pct_max}});
  }
  j["pose_estimator"] = ToString(run.config.base.pose_estimator);
  if (run.config.base.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry)
    j["vo_cameras"] = ToString(run.config.base.vo_cameras), j["vo_step_m"] = run.config.base.vo_step_m;
  std::vector<double> wheel, estimate;
  int steps = 0, converged = 0;
  for (const auto& t : run.trials) {
    if (!t.not_run.empty()) continue;
    wheel.push_back(t.wheel_drift_pct), estimate.push_back(t.estimate_drift_pct);
    steps += t.vo_steps, converged += t.vo_converged;
  }
  const nlohmann::json w = StatsJson(wheel, false), e = StatsJson(estimate, false);
  j["wheel"] = {{"drift_pct_mean", w["mean"]}, {"drift_pct_max", w["max"]}};
  j["drift_note"] =
      "final position error over the distance travelled, per trial; wheel: wheels and IMU on the same draws";
  if (run.config.base.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry) {
    j["vo"] = {{"drift_pct_mean", e["mean"]},
               {"drift_pct_max", e["max"]},
               {"converged_pct", steps > 0 ? 100.0 * converged / steps : 0.0},
               {"steps", steps}};
  } else {
    j["estimate"] = {{"drift_pct_mean", e["mean"]}, {"drift_pct_max", e["max"]}};
  }
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteRoverSlopesOutputs(const RoverSlopesRun& run,
                                                         const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "summary.json", RoverSlopesSummaryJson(run)); !ok) return ok;
  std::string csv =
      "terrain,trial,slip_pct_mean,slip_pct_max,wheel_drift_pct,estimate_drift_pct,vo_steps,vo_converged,tracker,"
      "targets,tracked,reason\n";
  for (const auto& t : run.trials) {
    if (!t.not_run.empty())
      csv += fmt::format("{},{},,,,,,,,,,\"not run: {}\"\n", models::ToString(t.terrain), t.trial, t.not_run);
    for (const auto& p : t.trackers)
      csv += fmt::format("{},{},{:.2f},{:.2f},{:.3f},{:.3f},{},{},{},{},{},\"{}\"\n", models::ToString(t.terrain),
                         t.trial, t.slip_pct_mean, t.slip_pct_max, t.wheel_drift_pct, t.estimate_drift_pct, t.vo_steps,
                         t.vo_converged, p.tracker, p.targets, p.tracked, p.reason);
  }
  return core::WriteFileAtomically(out_dir / "trials.csv", csv);
}

}  // namespace homing::scenarios
