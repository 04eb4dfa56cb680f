#include "homing/scenarios/tracking_loop.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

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

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::TrackResult& r, double track_ms) {
  FrameRecord f;
  f.index = frame.source_index >= 0 ? frame.source_index : k;
  f.t_s = frame.t_s;
  f.phase = frame.phase;
  f.model = r.model;
  f.level = r.level;
  // Tracked, but not vouched for by its covariance: UNCERTAIN, not NORMAL (the health).
  const bool uncertain = r.uncertain && r.status.state == core::TrackerState::kNormal;
  f.state = FrameStateOf(r.status.state, uncertain);
  f.tracked = r.target_found;
  if (const auto* edges = r.ReportOf("edge")) f.sites = edges->candidates, f.found = edges->used;
  if (const auto* klt = r.ReportOf("klt")) f.klt_points = klt->used;
  f.cMo_est = r.cMo;
  f.cMo_true = frame.cMo_true;
  f.track_ms = track_ms;
  for (int i = 0; i < 6; ++i) f.cov_diag[i] = r.covariance(i, i);
  f.distance_m = (frame.cMo_true ? *frame.cMo_true : r.cMo).translation().norm();
  if (frame.cMo_true) {  // seed 004's measure: % of the distance, degrees per axis
    const core::Vec3 dt = r.cMo.translation() - frame.cMo_true->translation();
    const core::Vec3 tu = core::LogSO3(r.cMo.rotation() * frame.cMo_true->rotation().transpose()) / core::kDeg;
    for (int i = 0; i < 3; ++i) f.err_pct[i] = 100.0 * dt[i] / f.distance_m, f.err_deg[i] = tu[i];
  }
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::target::PointStereoUpdate& u,
                        double track_ms) {
  FrameRecord f;
  f.index = frame.source_index >= 0 ? frame.source_index : k;
  f.t_s = frame.t_s;
  f.phase = frame.phase;
  f.model = "point_stereo";
  f.state = FrameStateOf(u.status.state);
  f.tracked = u.target_found;
  f.sites = frame.stereo_px_simulated_from_truth ? 1 : 0;
  f.found = u.target_found ? 1 : 0;
  f.cMo_est = core::SE3(core::Mat3::Identity(), u.p_r);
  f.cMo_true = frame.cMo_true;
  f.oriented = false;
  f.track_ms = track_ms;
  for (int i = 0; i < 3; ++i) f.cov_diag[i] = u.covariance(i, i);
  f.distance_m = (frame.cMo_true ? *frame.cMo_true : f.cMo_est).translation().norm();
  if (frame.cMo_true) {
    const core::Vec3 dt = u.p_r - frame.cMo_true->translation();
    for (int i = 0; i < 3; ++i) f.err_pct[i] = 100.0 * dt[i] / f.distance_m;
  }
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const DeadReckonedPoint& d, double track_ms) {
  tracker::target::PointStereoUpdate p;  // a point record, never found: nothing is measured
  p.status = {core::TrackerState::kNormal, 0};
  p.p_r = d.p_r;
  FrameRecord f = RecordFrame(k, frame, p, track_ms);
  f.model = "dead_reckoning";
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::vo::VoUpdate& u, double track_ms) {
  FrameRecord f;
  f.index = frame.source_index >= 0 ? frame.source_index : k;
  f.t_s = frame.t_s;
  f.phase = frame.phase;
  f.model = "vo";
  f.state = u.converged ? FrameState::kNormal : FrameState::kLost;
  f.tracked = u.converged;
  f.sites = u.keyframe_points, f.found = u.inliers;
  f.cMo_est = u.r1Mr0;
  f.cMo_true = frame.cMo_true;
  f.track_ms = track_ms;
  for (int i = 0; i < 6; ++i) f.cov_diag[i] = u.covariance(i, i);
  f.distance_m = u.r1Mr0.translation().norm();  // the step's length
  return f;
}

FrameRecord RecordFrame(int k, const AcquiredFrame& frame, const tracker::target::VisualTargetUpdate& u,
                        double track_ms) {
  tracker::target::PointStereoUpdate p;  // the same 3-D record as the point tracker's
  p.target_found = u.target_found, p.status = u.status, p.p_r = u.p_c, p.covariance = u.covariance_c;
  FrameRecord f = RecordFrame(k, frame, p, track_ms);
  f.model = "vtt";
  f.sites = 1;
  f.distance_m = (frame.cMo_true ? frame.cMo_true->translation() : u.p_c).norm();  // range from the left camera
  if (frame.cMo_true) {
    for (int i = 0; i < 3; ++i) f.err_pct[i] = 100.0 * (u.p_c[i] - frame.cMo_true->translation()[i]) / f.distance_m;
  }
  return f;
}

std::string FrameCsvHeader() {
  return "frame,t_s,phase,distance_m,model,level,tracked,state,sites,found,klt_points,gt_tx,gt_ty,gt_tz,gt_tux,gt_tuy,"
         "gt_tuz,est_tx,est_ty,est_tz,est_tux,est_tuy,est_tuz,err_x_pct,err_y_pct,err_z_pct,err_rx_deg,err_ry_deg,"
         "err_rz_deg,var_vx,var_vy,var_vz,var_wx,var_wy,var_wz,ms";
}

namespace {
// Three rotation cells, empty for a point target (no orientation), never zeros.
std::string RotationCells(const FrameRecord& f, const core::Vec3& r, int digits = 7) {
  if (!f.oriented) return ",,,";
  return fmt::format("{:.{}f},{:.{}f},{:.{}f},", r.x(), digits, r.y(), digits, r.z(), digits);
}
}  // namespace

std::string FrameCsvColumns(const FrameRecord& f) {
  std::string row = fmt::format("{},{:.4f},{},{:.6f},{},{},{},{},{},{},{},", f.index, f.t_s, f.phase, f.distance_m,
                                f.model, f.level, f.tracked ? 1 : 0, ToString(f.state), f.sites, f.found, f.klt_points);
  if (f.cMo_true) {
    const core::Vec3 g = f.cMo_true->translation(), gu = f.cMo_true->ThetaU();
    row += fmt::format("{:.7f},{:.7f},{:.7f},", g.x(), g.y(), g.z()) + RotationCells(f, gu);
  } else {
    row += ",,,,,,";  // no ground truth: empty cells, never zeros
  }
  const core::Vec3 e = f.cMo_est.translation(), eu = f.cMo_est.ThetaU();
  row += fmt::format("{:.7f},{:.7f},{:.7f},", e.x(), e.y(), e.z()) + RotationCells(f, eu);
  if (f.cMo_true) {
    row += fmt::format("{:.5f},{:.5f},{:.5f},", f.err_pct[0], f.err_pct[1], f.err_pct[2]) +
           RotationCells(f, core::Vec3(f.err_deg[0], f.err_deg[1], f.err_deg[2]), 5);
  } else {
    row += ",,,,,,";
  }
  row += fmt::format("{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3f}", f.cov_diag[0], f.cov_diag[1], f.cov_diag[2],
                     f.cov_diag[3], f.cov_diag[4], f.cov_diag[5], f.track_ms);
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
  return !(t_pct <= kFalseConfidentPct) || (f.oriented && !(r_deg <= kFalseConfidentDeg));
}

}  // namespace

bool FalseConfident(const FrameRecord& f) { return f.cMo_true && f.state == FrameState::kNormal && PastTheBound(f); }

nlohmann::json TrackingSummaryJson(const std::vector<FrameRecord>& frames) {
  std::vector<double> e[6], ms;
  int tracked = 0;
  bool truth = !frames.empty(), oriented = true;
  for (const FrameRecord& f : frames) {
    for (int i = 0; i < 3; ++i) e[i].push_back(f.err_pct[i]), e[3 + i].push_back(f.err_deg[i]);
    ms.push_back(f.track_ms);
    tracked += f.tracked;
    truth = truth && f.cMo_true.has_value();
    oriented = oriented && f.oriented;
  }
  nlohmann::json j;
  j["frames"] = frames.size();
  j["tracked_frames"] = tracked;
  j["model_switches"] = ModelSwitches(frames);
  j["uncertain_frames"] = std::ranges::count_if(frames, Uncertain);
  const nlohmann::json m = StatsJson(ms, false);
  j["ms_per_frame"] = {{"mean", m["mean"]}, {"std", m["sd"]}};
  if (truth) {
    j["false_confident_frames"] = std::ranges::count_if(frames, FalseConfident);
    // The health's false alarms: UNCERTAIN while the pose was within the bound.
    j["uncertain_within_bound_frames"] =
        std::ranges::count_if(frames, [](const FrameRecord& f) { return Uncertain(f) && !PastTheBound(f); });
    j["error"] = PoseErrorJson(e);
    if (!oriented) {  // a point target has no orientation to be wrong about
      for (const char* key : {"rot_x_deg", "rot_y_deg", "rot_z_deg"}) j["error"].erase(key);
    }
    j["error_note"] =
        "position: |error| in the camera frame as % of the camera-target distance; rotation: |theta-u| per axis";
  }
  return j;
}

}  // namespace homing::scenarios
