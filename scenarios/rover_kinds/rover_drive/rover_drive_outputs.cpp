// The closed-loop drive's summary, logs and images (seed 001 Table I; seed 000 5.6's
// engineering data products).
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/rover_drive.hpp"
#include "homing/scenarios/rover_products.hpp"
#include "homing/scenarios/run_summary.hpp"

namespace homing::scenarios {
namespace {

nlohmann::json RowJson(const RoverDriveRow& r) {
  return {{"tracker", r.tracker},
          {"runs", r.runs},
          {"reached_goal", r.reached_goal},
          {"tracked", r.tracked},
          {"approach_error_cm", {{"rms", r.error_cm_rms}, {"max", r.error_cm_max}, {"3sigma", r.error_cm_3sigma}}},
          {"stops_mean", r.stops_mean},
          {"ms_per_update_mean", r.ms_per_update_mean}};
}

std::string RunsCsv(const RoverDriveRuns& result) {
  std::string csv =
      "tracker,run,seed,outcome,failure,stops,designated_px_x,designated_px_y,designation_range_m,"
      "designation_error_cm,final_distance_m,final_target_error_cm,final_error_px,final_error_surface_cm,tracked,"
      "travelled_m,odometry_drift_pct\n";
  for (const auto& r : result.runs) {
    csv += fmt::format(
        "{},{},{},{},\"{}\",{},{:.2f},{:.2f},{:.3f},{:.3f},{:.4f},{:.3f},{:.3f},{:.3f},{},{:.3f},{:.3f}\n", r.tracker,
        r.run, r.seed, core::ToString(r.outcome), r.failure, r.stops.size(), r.designated_px.x(), r.designated_px.y(),
        r.designation_range_m, r.designation_error_cm, r.final_distance_m, r.final_target_error_cm, r.final_error_px,
        r.final_error_surface_cm, r.tracked ? 1 : 0, r.travelled_m, r.odometry_drift_pct);
  }
  return csv;
}

std::string StopsCsv(const RoverDriveRuns& result) {
  std::string csv =
      "tracker,run," + FrameCsvHeader() + "," + UpdateCsvHeader() +
      ",true_px_x,true_px_y,true_distance_m,estimated_distance_m,target_error_cm,step_m,step_limited_by\n";
  for (const auto& r : result.runs) {
    for (const auto& s : r.stops) {
      csv += fmt::format("{},{},{},{},{:.3f},{:.3f},{:.4f},{:.4f},{:.3f},{:.4f},{}\n", r.tracker, r.run,
                         FrameCsvColumns(s.record), UpdateCsvColumns(s.update), s.truth_px.x(), s.truth_px.y(),
                         s.true_distance_m, s.estimated_distance_m, s.target_error_cm, s.step.step_m,
                         core::ToString(s.step.limited_by));
    }
  }
  return csv;
}

// Run 0 of each configuration: the designation, the final image (tracked point green,
// the true point blue) and the subframe strip.
std::expected<void, std::string> WriteDriveImages(const RoverDriveRuns& result, const std::filesystem::path& out_dir) {
  for (const auto& r : result.runs) {
    if (r.run != 0 || r.first_left.empty()) continue;
    if (r.dead_reckoning) {
      if (auto ok = WritePngAtomically(out_dir / "designation.png",
                                       WithCrosses(r.first_left, {{r.designated_px, cv::Scalar(0, 255, 255)}}));
          !ok)
        return ok;
      continue;
    }
    if (!r.final_left.empty() && !r.stops.empty()) {
      const auto& last = r.stops.back();
      const auto image = WithCrosses(
          r.final_left, {{last.truth_px, cv::Scalar(255, 128, 0)}, {last.update.left_px, cv::Scalar(0, 255, 0)}});
      if (auto ok = WritePngAtomically(out_dir / fmt::format("final_{}.png", r.tracker), image); !ok) return ok;
    }
    if (r.subframe_strip.empty()) continue;
    if (auto ok = WritePngAtomically(out_dir / fmt::format("subframes_{}.png", r.tracker), r.subframe_strip); !ok)
      return ok;
  }
  return {};
}

}  // namespace

std::string RoverDriveSummaryJson(const RoverDriveRuns& result) {
  const auto& c = result.config;
  const auto& b = result.budget;
  nlohmann::json j;
  j["kind"] = "rover_drive";
  j["name"] = c.name;
  j["runs"] = c.runs;
  j["seed"] = c.base.seed;
  j["start_distance_m"] = c.base.start_distance_m;
  j["goal_distance_m"] = c.goal_distance_m;
  j["slip"] = {{"mean", c.base.slip_mean}, {"sigma", c.base.slip_sigma}};
  j["pose_estimator"] = ToString(c.base.pose_estimator);
  if (c.base.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry)
    j["vo_cameras"] = ToString(c.base.vo_cameras), j["vo_step_m"] = c.base.vo_step_m;
  j["wheel"] = {{"drift_pct_mean", result.odometry_drift_pct_mean},
                {"note", "the dead-reckoned runs (tracker none): no images, so the wheels (and IMU) alone"}};
  if (c.base.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry) {
    double drift = 0.0;
    int n = 0;
    for (const auto& r : result.runs)
      if (!r.dead_reckoning && r.failure.empty()) drift += r.odometry_drift_pct, ++n;
    j["vo"] = {{"drift_pct_mean", n > 0 ? drift / n : 0.0},
               {"steps", result.vo_steps},
               {"converged", result.vo_converged},
               {"converged_pct", result.vo_steps > 0 ? 100.0 * result.vo_converged / result.vo_steps : 0.0}};
  }
  j["render_ms_per_stereo_pair"] = result.render_ms_per_pair;
  j["designation_error_cm"] = {{"rms", result.designation_error_cm_rms},
                               {"3sigma", result.designation_error_cm_3sigma}};
  j["seed001_table1_model_3sigma_cm"] = {{"designation", 100.0 * b.designation_error_m},
                                         {"no_tracking", 100.0 * b.no_tracking_error_m},
                                         {"tracking_1px_drift", 100.0 * b.TrackingError(1.0)},
                                         {"tracking_10px_drift", 100.0 * b.TrackingError(10.0)}};
  j["approach_error_note"] =
      "|estimated - true| target position in the rover frame at the goal; 3sigma = 3 x rms over the runs; tracker "
      "'none' keeps the designation's goal and dead reckons on the same draws";
  j["table"] = nlohmann::json::array();
  for (const auto& r : result.table) j["table"].push_back(RowJson(r));
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteRoverDriveOutputs(const RoverDriveRuns& result,
                                                        const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "summary.json", RoverDriveSummaryJson(result)); !ok) return ok;
  if (auto ok = core::WriteFileAtomically(out_dir / "runs.csv", RunsCsv(result)); !ok) return ok;
  if (auto ok = core::WriteFileAtomically(out_dir / "stops.csv", StopsCsv(result)); !ok) return ok;
  return WriteDriveImages(result, out_dir);
}

}  // namespace homing::scenarios
