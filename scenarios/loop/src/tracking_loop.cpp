#include "homing/scenarios/tracking_loop.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "homing/core/percentile.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"
#include "homing/scenarios/run_summary.hpp"

namespace homing::scenarios {

std::string_view ToString(FrameState state) {
  switch (state) {
    case FrameState::kNormal:
      return "NORMAL";
    case FrameState::kUncertain:
      return "UNCERTAIN";
    case FrameState::kLost:
      return "LOST";
    case FrameState::kFailed:
      return "FAILED";
  }
  return "FAILED";
}

FrameState FrameStateOf(core::TrackerState state, bool uncertain) {
  switch (state) {
    case core::TrackerState::kNormal:
      return uncertain ? FrameState::kUncertain : FrameState::kNormal;
    case core::TrackerState::kLost:
      return FrameState::kLost;
    case core::TrackerState::kFailed:
      return FrameState::kFailed;
  }
  return FrameState::kFailed;
}

Estimate Estimate::Pose(const core::SE3& pose, const core::Mat6& covariance) {
  return {Type::kPose, pose, core::Vec3::Zero(), covariance};
}

Estimate Estimate::Point(const core::Vec3& point, const core::Mat3& covariance) {
  Estimate e{Type::kPoint, core::SE3(), point, core::Mat6::Zero()};
  e.covariance.topLeftCorner<3, 3>() = covariance;
  return e;
}

namespace {

FrameRecord RecordOf(int k, const AcquiredFrame& frame, std::string model, double track_ms) {
  FrameRecord f;
  f.index = frame.source_index >= 0 ? frame.source_index : k;
  f.t_s = frame.t_s;
  f.phase = frame.phase;
  f.model = std::move(model);
  f.truth = frame.truth;
  f.track_ms = track_ms;
  return f;
}

}  // namespace

void ScoreAgainstTruth(FrameRecord& f) {
  f.distance_m = (f.truth ? f.truth->position() : f.estimate.position()).norm();
  if (!f.truth) return;
  const core::Vec3 dt = f.estimate.position() - f.truth->position();
  for (int i = 0; i < 3; ++i) f.err_pct[i] = 100.0 * dt[i] / f.distance_m;
  if (!f.estimate.oriented() || !f.truth->oriented) return;
  const core::Vec3 tu = core::LogSO3(f.estimate.pose.rotation() * f.truth->pose.rotation().transpose()) / core::kDeg;
  for (int i = 0; i < 3; ++i) f.err_deg[i] = tu[i];
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::TrackResult& r, double track_ms) {
  FrameRecord f = RecordOf(k, frame, r.model, track_ms);
  f.level = r.level;
  // Tracked, but not vouched for by its covariance: UNCERTAIN, not NORMAL (the health).
  const bool uncertain = r.uncertain && r.status.state == core::TrackerState::kNormal;
  f.state = FrameStateOf(r.status.state, uncertain);
  f.tracked = r.target_found;
  if (const auto* edges = r.ReportOf("edge")) {
    f.sites = edges->candidates, f.found = edges->used;
    f.found_fraction = edges->found_fraction, f.dropped = edges->dropped;
  }
  if (const auto* klt = r.ReportOf("klt")) f.klt_points = klt->used;
  f.estimate = Estimate::Pose(r.cMo, r.covariance);
  if (r.iterations > 0) f.residual_px = r.residual_rms_px;
  f.start_chamfer_px = r.start_fit_px, f.start_explained = r.start_explained;
  if (r.target_found) {
    f.sigma_position_pct = 100.0 * std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()) / r.cMo.translation().norm();
    f.sigma_rotation_deg = std::sqrt(r.covariance.bottomRightCorner<3, 3>().trace()) / core::kDeg;
  }
  f.reacquiring = r.reacquiring, f.reacquired = r.reacquired;
  f.reason = std::string(r.reacquiring && !r.reacquired ? "reacquiring:" : "") + std::string(ToString(r.reason));
  ScoreAgainstTruth(f);
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::target::PointStereoUpdate& u,
                        double track_ms) {
  FrameRecord f = RecordOf(k, frame, "point_stereo", track_ms);
  f.state = FrameStateOf(u.status.state);
  f.tracked = u.target_found;
  f.sites = frame.stereo_px_simulated_from_truth ? 1 : 0;
  f.found = u.target_found ? 1 : 0;
  f.estimate = Estimate::Point(u.p_r, u.covariance);
  ScoreAgainstTruth(f);
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const DeadReckonedPoint& d, double track_ms) {
  FrameRecord f = RecordOf(k, frame, "dead_reckoning", track_ms);  // never found: nothing is measured
  f.estimate = Estimate::Point(d.p_r, core::Mat3::Zero());
  ScoreAgainstTruth(f);
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::vo::VoUpdate& u, double track_ms) {
  FrameRecord f = RecordOf(k, frame, "vo", track_ms);
  f.state = u.converged ? FrameState::kNormal : FrameState::kLost;
  f.tracked = u.converged;
  f.sites = u.keyframe_points, f.found = u.inliers;
  f.estimate = Estimate::Pose(u.r1Mr0, u.covariance);
  f.distance_m = u.r1Mr0.translation().norm();  // the step's length
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::target::VisualTargetUpdate& u,
                        double track_ms) {
  FrameRecord f = RecordOf(k, frame, "vtt", track_ms);  // range from the left camera
  f.state = FrameStateOf(u.status.state);
  f.tracked = u.target_found;
  f.sites = 1;
  f.found = u.target_found ? 1 : 0;
  f.estimate = Estimate::Point(u.p_c, u.covariance_c);
  ScoreAgainstTruth(f);
  return f;
}

std::string FrameCsvHeader() {
  return "frame,t_s,phase,distance_m,model,level,tracked,state,sites,found,klt_points,gt_tx,gt_ty,gt_tz,gt_tux,gt_tuy,"
         "gt_tuz,est_tx,est_ty,est_tz,est_tux,est_tuy,est_tuz,err_x_pct,err_y_pct,err_z_pct,err_rx_deg,err_ry_deg,"
         "err_rz_deg,var_vx,var_vy,var_vz,var_wx,var_wy,var_wz,ms,found_fraction,dropped,residual_px,start_chamfer_px,"
         "start_explained,sigma_pos_pct,sigma_rot_deg,reacquiring,reason";
}

namespace {
// Three rotation cells, empty for a point target (no orientation), never zeros.
std::string RotationCells(bool oriented, const core::Vec3& r, int digits = 7) {
  if (!oriented) return ",,,";
  return fmt::format("{:.{}f},{:.{}f},{:.{}f},", r.x(), digits, r.y(), digits, r.z(), digits);
}
}  // namespace

std::string FrameCsvColumns(const FrameRecord& f) {
  std::string row = fmt::format("{},{:.4f},{},{:.6f},{},{},{},{},{},{},{},", f.index, f.t_s, f.phase, f.distance_m,
                                f.model, f.level, f.tracked ? 1 : 0, ToString(f.state), f.sites, f.found, f.klt_points);
  const bool oriented = f.estimate.oriented() && (!f.truth || f.truth->oriented);
  if (f.truth) {
    const core::Vec3 g = f.truth->position(), gu = f.truth->pose.ThetaU();
    row += fmt::format("{:.7f},{:.7f},{:.7f},", g.x(), g.y(), g.z()) + RotationCells(oriented, gu);
  } else {
    row += ",,,,,,";  // no ground truth: empty cells, never zeros
  }
  const core::Vec3 e = f.estimate.position(), eu = f.estimate.pose.ThetaU();
  row += fmt::format("{:.7f},{:.7f},{:.7f},", e.x(), e.y(), e.z()) + RotationCells(oriented, eu);
  if (f.truth) {
    row += fmt::format("{:.5f},{:.5f},{:.5f},", f.err_pct[0], f.err_pct[1], f.err_pct[2]) +
           RotationCells(oriented, core::Vec3(f.err_deg[0], f.err_deg[1], f.err_deg[2]), 5);
  } else {
    row += ",,,,,,";
  }
  const core::Mat6& c = f.estimate.covariance;
  row += fmt::format("{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3f},", c(0, 0), c(1, 1), c(2, 2), c(3, 3), c(4, 4),
                     c(5, 5), f.track_ms);
  auto measured = [](double v, int digits) { return v < 0.0 ? std::string() : fmt::format("{:.{}f}", v, digits); };
  row += fmt::format("{},{},{},{},{},{},{},{},{}", measured(f.found_fraction, 3), f.dropped, measured(f.residual_px, 3),
                     measured(f.start_chamfer_px, 3), measured(f.start_explained, 3), measured(f.sigma_position_pct, 4),
                     measured(f.sigma_rotation_deg, 3), f.reacquiring ? 1 : 0, f.reason);
  return row;
}

std::string FramesCsv(const std::vector<FrameRecord>& frames) {
  std::string csv = FrameCsvHeader() + "\n";
  for (const FrameRecord& f : frames) csv += FrameCsvColumns(f) + "\n";
  return csv;
}

int ModelSwitches(const std::vector<FrameRecord>& frames) {
  int switches = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) switches += frames[i].model != frames[i - 1].model;
  return switches;
}

namespace {

bool Uncertain(const FrameRecord& f) { return f.state == FrameState::kUncertain; }

bool PastTheBound(const FrameRecord& f) {
  const double t_pct = std::hypot(f.err_pct[0], f.err_pct[1], f.err_pct[2]);
  const double r_deg = std::hypot(f.err_deg[0], f.err_deg[1], f.err_deg[2]);
  return !(t_pct <= kFalseConfidentPct) || (f.estimate.oriented() && !(r_deg <= kFalseConfidentDeg));
}

// A tracked frame within an accuracy bar: |x|, |y| and |z| in % of the distance, each
// rotation axis in degrees (at most the bar, as the summary's targets read).
bool WithinBar(const FrameRecord& f, double xy_pct, double z_pct, double rot_deg) {
  if (!f.tracked || !f.truth) return false;
  const bool t =
      std::abs(f.err_pct[0]) <= xy_pct && std::abs(f.err_pct[1]) <= xy_pct && std::abs(f.err_pct[2]) <= z_pct;
  const double r = std::max({std::abs(f.err_deg[0]), std::abs(f.err_deg[1]), std::abs(f.err_deg[2])});
  return t && (!f.estimate.oriented() || r <= rot_deg);
}
bool WithinSeedBar(const FrameRecord& f) { return WithinBar(f, 0.08, 0.5, 2.0); }  // seed 004 IV.B
bool WithinC2(const FrameRecord& f) { return WithinBar(f, 0.04, 0.25, 1.0); }      // C2: half the seed's

// The recovery counts: frames per state, re-acquisitions and the frames they took, and
// whether the target was held from the first frame to the last without a FAILED frame.
void AddRecoveryCounts(const std::vector<FrameRecord>& frames, nlohmann::json& j) {
  auto count = [&](auto pred) { return static_cast<int>(std::ranges::count_if(frames, pred)); };
  j["lost_frames"] = count([](const FrameRecord& f) { return f.state == FrameState::kLost; });
  j["failed_frames"] = count([](const FrameRecord& f) { return f.state == FrameState::kFailed; });
  j["reacquisitions"] = count([](const FrameRecord& f) { return f.reacquired; });
  j["reacquisition_frames"] = count([](const FrameRecord& f) { return f.reacquiring; });
  j["tracked_start_to_end"] =
      !frames.empty() && frames.front().tracked && frames.back().tracked && j["failed_frames"].get<int>() == 0;
}

}  // namespace

bool FalseConfident(const FrameRecord& f) { return f.truth && f.state == FrameState::kNormal && PastTheBound(f); }

bool MeetsSeedAccuracy(const std::vector<FrameRecord>& frames) {
  return std::ranges::all_of(frames, [](const FrameRecord& f) {
    if (FalseConfident(f)) return false;
    return !f.tracked || !f.truth || WithinSeedBar(f);
  });
}

nlohmann::json TrackingSummaryJson(const std::vector<FrameRecord>& frames) {
  std::vector<double> e[6], ms;  // over the tracked frames: an untracked frame's pose is no estimate
  int tracked = 0;
  bool truth = !frames.empty(), oriented = true;
  for (const FrameRecord& f : frames) {
    truth = truth && f.truth.has_value();
    oriented = oriented && f.estimate.oriented();
    if (!f.tracked) continue;
    for (int i = 0; i < 3; ++i) e[i].push_back(f.err_pct[i]), e[3 + i].push_back(f.err_deg[i]);
    ms.push_back(f.track_ms);
    ++tracked;
  }
  nlohmann::json j;
  j["frames"] = frames.size();
  j["tracked_frames"] = tracked;
  j["untracked_frames"] = static_cast<int>(frames.size()) - tracked;
  j["model_switches"] = ModelSwitches(frames);
  j["uncertain_frames"] = std::ranges::count_if(frames, Uncertain);
  AddRecoveryCounts(frames, j);
  if (!frames.empty()) j["first_frame_ms"] = frames.front().track_ms;  // acquisition's cost, tracked or not
  if (tracked > 0) {
    const nlohmann::json m = StatsJson(ms, false);
    j["ms_per_frame"] = {{"mean", m["mean"]}, {"std", m["sd"]}};  // tracked frames
    // The latency's tail: a frame's Track() time at the 50th, 95th, 99th percentile and worst.
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    j["ms_per_frame"]["p50"] = core::NearestRankPercentile(sorted, 50);
    j["ms_per_frame"]["p95"] = core::NearestRankPercentile(sorted, 95);
    j["ms_per_frame"]["p99"] = core::NearestRankPercentile(sorted, 99);
    j["ms_per_frame"]["max"] = sorted.back();
  }
  if (truth) {
    j["false_confident_frames"] = std::ranges::count_if(frames, FalseConfident);
    // The health's false alarms: UNCERTAIN while the pose was within the bound.
    j["uncertain_within_bound_frames"] =
        std::ranges::count_if(frames, [](const FrameRecord& f) { return Uncertain(f) && !PastTheBound(f); });
    j["frames_within_seed_bar"] = std::ranges::count_if(frames, WithinSeedBar);
    j["frames_within_c2"] = std::ranges::count_if(frames, WithinC2);
    j["uncertain_within_seed_bar_frames"] =
        std::ranges::count_if(frames, [](const FrameRecord& f) { return Uncertain(f) && WithinSeedBar(f); });
  }
  if (truth && tracked > 0) {  // no statistics of nothing: without a tracked frame there is no error
    j["error"] = PoseErrorJson(e);
    if (!oriented) {  // a point target has no orientation to be wrong about
      for (const char* key : {"rot_x_deg", "rot_y_deg", "rot_z_deg"}) j["error"].erase(key);
    }
    j["error_note"] =
        "over the tracked frames (untracked_frames beside them); position: |error| in the camera frame as % of the "
        "camera-target distance; rotation: |theta-u| per axis";
  }
  return j;
}

}  // namespace homing::scenarios
