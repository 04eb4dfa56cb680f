#include "homing/scenarios/rover.hpp"

#include <fmt/format.h>

#include <tbb/parallel_for.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "homing/core/atomic_file.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"
#include "homing/scenarios/navcam_rig.hpp"
#include "homing/scenarios/rover_data_set.hpp"
#include "homing/scenarios/rover_peers.hpp"
#include "homing/scenarios/rover_products.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/run_summary.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec2;
using core::Vec3;

// One target through one subsequence of the data set, as a kind of the one frame loop:
// frame k is the update at stop order[k + 1] (order[0] is the designation). Tracker is
// homing's VisualTargetTracker or a peer.
tracker::target::VisualTargetUpdate UpdateOn(tracker::target::VisualTargetTracker& t, const DataStop& s) {
  return t.Update(s.stop);
}
tracker::target::VisualTargetUpdate UpdateOn(PeerTracker& t, const DataStop& s) { return t.Update(s.stop.left); }

template <typename Tracker>
struct TargetRunKind {
  const DataSet& data;
  const std::vector<int>& order;
  const PickedTarget& target;
  std::vector<tracker::target::VisualTargetUpdate>& updates;

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, Tracker& t) {
    if (k + 1 >= static_cast<int>(order.size())) return std::nullopt;
    double driven = 0.0;  // the odometry's distance since the last update
    for (int j = order[k] + 1; j <= order[k + 1]; ++j) driven += data.stops[j].commanded_since_last_m;
    if constexpr (requires { t.Drove(driven); }) t.Drove(driven);
    AcquiredFrame f;
    f.image = data.stops[order[k + 1]].stop.left;
    f.t_s = k + 1;
    f.source_index = order[k + 1];
    // The truth in the true left camera's frame, as the update's p_c is in the estimated one.
    f.truth = Truth::Point(core::PlacedCamera{data.stops[order[k + 1]].left_true}.InCamera(target.p_s));
    return f;
  }
  tracker::target::VisualTargetUpdate Track(Tracker& t, const AcquiredFrame& f) {
    updates.push_back(UpdateOn(t, data.stops[f.source_index]));
    return updates.back();
  }
  std::expected<bool, core::Error> Act(int, Tracker&, const tracker::target::VisualTargetUpdate& u,
                                       const FrameRecord&) {
    return u.status.state != core::TrackerState::kFailed;  // FAILED stays failed: the run is over
  }
};

std::vector<int> StopOrder(int stops, int skip) {
  std::vector<int> order;
  for (int i = 0; i < stops; i += skip + 1) order.push_back(i);
  if (order.back() != stops - 1) order.push_back(stops - 1);  // always score at the final stop
  return order;
}

RoverTargetRun NewRun(const RoverConfig& c, const std::string& name, bool peer, int skip, int index,
                      const PickedTarget& target) {
  RoverTargetRun run;
  run.tracker = name, run.peer = peer, run.skip = skip, run.target = index, run.boundary = target.boundary;
  run.designated_px = target.designated_px;
  const StepSize step = StepOf(c, skip);
  run.step_pct = step.pct, run.step_deg = step.deg;
  return run;
}

// Tracks one target through the subsequence and scores the final estimate (scoring only).
template <typename Tracker>
void TrackAndScore(const RoverConfig& c, const DataSet& data, const std::vector<int>& order, const PickedTarget& target,
                   Tracker& tracker, RoverTargetRun& run) {
  TargetRunKind<Tracker> kind{data, order, target, run.updates};
  auto frames = RunTrackingLoop(kind, tracker);
  if (frames) run.frames = std::move(*frames);
  if (run.updates.empty()) return;
  for (std::size_t i = 0; i < run.updates.size(); ++i) {
    const auto px = data.stops[order[i + 1]].left_true.Project(target.p_s);
    run.truth_px.push_back(px ? px->pixel : core::Vec2(-1, -1));
  }
  const auto& last = run.updates.back();
  run.failed = last.status.state == core::TrackerState::kFailed;
  const DataStop& final_stop = data.stops[order[run.updates.size()]];
  const auto truth_px = final_stop.left_true.Project(target.p_s);
  if (!truth_px) return;
  const double range_m = (target.p_s - final_stop.left_true.cahv.C).norm();
  run.final_error_px = (last.left_px - truth_px->pixel).norm();
  run.final_error_cm = 100.0 * run.final_error_px * range_m / c.navcam.FocalPx();
  run.final_3d_error_cm = 100.0 * (last.p_c - core::PlacedCamera{final_stop.left_true}.InCamera(target.p_s)).norm();
  run.tracked = !run.failed && run.final_error_cm <= 1.0;  // seed 000 section 3
}

// A designated tracker's run, or the designation's failure.
template <typename Tracker>
RoverTargetRun StartedRun(const RoverConfig& c, const DataSet& data, int skip, const PickedTarget& target,
                          std::expected<Tracker, std::string>& tracker, RoverTargetRun run) {
  if (!tracker) {
    run.failed = true;
    run.designation_error = tracker.error();
    return run;
  }
  TrackAndScore(c, data, StopOrder(static_cast<int>(data.stops.size()), skip), target, *tracker, run);
  return run;
}

RoverTargetRun RunTarget(const RoverConfig& c, const DataSet& data, const RoverTrackerConfig& cfg, int skip, int index,
                         const PickedTarget& target) {
  RoverTargetRun run = NewRun(c, cfg.name, false, skip, index, target);
  auto tracker =
      c.designation == RoverConfig::Designation::kPixel
          ? tracker::target::VisualTargetTracker::Designate(data.stops[0].stop, target.designated_px, cfg.params)
          : tracker::target::VisualTargetTracker::DesignatePoint(data.stops[0].stop, target.designated_s,
                                                                 c.designation_sigma_m, cfg.params);
  return StartedRun(c, data, skip, target, tracker, std::move(run));
}

RoverTargetRun RunPeerTarget(const RoverConfig& c, const DataSet& data, const RoverPeerConfig& cfg, int skip, int index,
                             const PickedTarget& target) {
  RoverTargetRun run = NewRun(c, cfg.name, true, skip, index, target);
  auto tracker = PeerTracker::Create(cfg, data.stops[0].stop.left, target.designated_px);
  return StartedRun(c, data, skip, target, tracker, std::move(run));
}

// Every (configuration or peer, skip, target) run: independent, so they run in parallel
// (each on one core: the per-update times stay single-threaded), in a fixed order.
std::vector<RoverTargetRun> RunAllTargets(const RoverConfig& c, const DataSet& data,
                                          const std::vector<PickedTarget>& targets) {
  struct Job {
    int tracker = -1, peer = -1, skip = 0, target = 0;
  };
  std::vector<Job> jobs;
  for (int t = 0; t < static_cast<int>(c.trackers.size()); ++t)
    for (int skip : c.skips)
      for (int i = 0; i < static_cast<int>(targets.size()); ++i) jobs.push_back({t, -1, skip, i});
  for (int p = 0; p < static_cast<int>(c.peers.size()); ++p)
    for (int skip : c.skips)
      for (int i = 0; i < static_cast<int>(targets.size()); ++i) jobs.push_back({-1, p, skip, i});
  std::vector<RoverTargetRun> runs(jobs.size());
  std::vector<char> ran(jobs.size(), 0);
  // The outermost many-run kind counts (rover_slopes counts its trials, not these).
  const bool counting = CurrentProgress().tasks_total == 0;
  if (counting) ExpectTasks(static_cast<std::int64_t>(jobs.size()));
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t j) {
    if (StopRequested()) return;  // Ctrl-C: the runs done so far are the result
    const Job& job = jobs[j];
    runs[j] = job.tracker >= 0 ? RunTarget(c, data, c.trackers[job.tracker], job.skip, job.target, targets[job.target])
                               : RunPeerTarget(c, data, c.peers[job.peer], job.skip, job.target, targets[job.target]);
    if (StopRequested()) return;  // cut short by the stop: not a whole run, dropped
    ran[j] = 1;
    if (counting) CountTask();
  });
  for (std::size_t j = jobs.size(); j-- > 0;)
    if (!ran[j]) runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(j));
  return runs;
}

RoverTableRow Row(const RoverConfig& c, const std::string& name, bool peer, int skip,
                  const std::vector<RoverTargetRun>& runs) {
  RoverTableRow row;
  const StepSize step = StepOf(c, skip);
  row.tracker = name, row.peer = peer, row.step_pct = step.pct, row.step_deg = step.deg;
  row.goal = !peer && name == c.goal_tracker;
  int updates = 0;
  for (const auto& r : runs) {
    if (r.tracker != name || r.skip != skip) continue;
    ++row.targets;
    row.boundary_targets += r.boundary ? 1 : 0;
    for (const auto& f : r.frames) row.ms_per_update_mean += f.track_ms, ++updates;
    for (std::size_t i = 0; i < r.updates.size() && i < r.truth_px.size(); ++i) {
      const auto& u = r.updates[i];
      row.normal_while_off += u.status.state == core::TrackerState::kNormal && r.truth_px[i].x() >= 0.0 &&
                              (u.left_px - r.truth_px[i]).norm() > kFalseMatchPx;
    }
    if (!r.tracked) continue;
    ++row.tracked;
    row.boundary_tracked += r.boundary ? 1 : 0;
    row.final_error_cm_mean += r.final_error_cm;
    row.final_error_cm_max = std::max(row.final_error_cm_max, r.final_error_cm);
  }
  if (row.tracked > 0) row.final_error_cm_mean /= row.tracked;
  if (updates > 0) row.ms_per_update_mean /= updates;
  return row;
}

std::vector<RoverTableRow> Table(const RoverConfig& c, const std::vector<RoverTargetRun>& runs) {
  std::vector<RoverTableRow> rows;
  for (const auto& t : c.trackers)
    for (int skip : c.skips) rows.push_back(Row(c, t.name, false, skip, runs));
  for (const auto& p : c.peers)
    for (int skip : c.skips) rows.push_back(Row(c, p.name, true, skip, runs));
  return rows;
}

// Seed 001 Fig. 15/17: the 161x161 subframe around the tracked point at every update of
// one run, side by side, the 21x21 window drawn.
cv::Mat TrackerSubframeStrip(const DataSet& data, const std::vector<RoverTargetRun>& runs, const std::string& tracker) {
  const auto run = std::find_if(runs.begin(), runs.end(), [&](const RoverTargetRun& r) {
    return r.tracker == tracker && r.skip == 0 && r.target == 0;
  });
  if (run == runs.end()) return {};
  std::vector<cv::Mat> subframes;
  for (std::size_t u = 0; u < run->updates.size(); ++u)
    subframes.push_back(Subframe(data.stops[u + 1].stop.left, run->updates[u].left_px));
  return SubframeStrip(subframes);
}

}  // namespace

std::expected<RoverRun, core::Error> RunRover(const RoverConfig& config) {
  RoverConfig c = config;
  if (c.trackers.empty()) c.trackers = DefaultRoverTrackers();
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  auto world = sim::RoverWorld::Create(c.world);
  if (!world) return std::unexpected(core::Error::BadInput("world: " + world.error()));
  const NavcamRig rig(c.navcam);
  auto data = CollectDataSet(c, *world, rig);
  if (!data) return std::unexpected(data.error());
  RoverRun out;
  out.config = c, out.stops = static_cast<int>(data->stops.size()), out.render_ms_per_pair = data->render_ms_per_pair;
  const std::vector<PickedTarget> targets = PickTargets(c, *world, *data, c.trackers.front().params.template_px);
  if (static_cast<int>(targets.size()) < c.targets + c.boundary_targets) {
    return std::unexpected(
        core::Error::BadInput(fmt::format("only {} of {} targets fit on rock {} in the first image", targets.size(),
                                          c.targets + c.boundary_targets, c.target_rock)));
  }
  out.runs = RunAllTargets(c, *data, targets);
  if (!data->slip_pct.empty()) {
    out.slip_pct_max = *std::max_element(data->slip_pct.begin(), data->slip_pct.end());
    for (double v : data->slip_pct) out.slip_pct_mean += v / data->slip_pct.size();
  }
  out.travelled_m = data->travelled_m;
  out.odometry_drift_pct = data->travelled_m > 0 ? 100.0 * data->odometry_error_m / data->travelled_m : 0.0;
  out.wheel_drift_pct = data->travelled_m > 0 ? 100.0 * data->wheel_error_m / data->travelled_m : 0.0;
  out.vo_steps = data->vo.steps, out.vo_converged = data->vo.converged, out.vo_failures = data->vo.failures;
  out.vo_ms_mean = data->vo.steps > 0 ? data->vo.ms_total / data->vo.steps : 0.0;
  std::vector<double> ms;
  for (const auto& r : out.runs)
    for (const auto& f : r.frames)
      if (!r.peer) ms.push_back(f.track_ms);
  out.table = Table(c, out.runs);
  out.first_left = data->stops.front().stop.left, out.final_left = data->stops.back().stop.left;
  for (const auto& e : data->exposures)
    out.exposure_electrons_per_radiance.push_back(e.electrons_per_radiance),
        out.subframe_fraction.push_back(e.subframe_fraction);
  out.subframe_strip = TrackerSubframeStrip(*data, out.runs, c.trackers.back().name);
  const nlohmann::json stats = StatsJson(ms, false);
  out.ms_per_update_mean = stats["mean"], out.ms_per_update_std = stats["sd"];
  return out;
}

namespace {

std::expected<void, std::string> WriteRoverImages(const RoverRun& run, const std::filesystem::path& out_dir) {
  if (run.first_left.empty()) return {};
  std::vector<std::pair<core::Vec2, cv::Scalar>> designated;
  for (const auto& r : run.runs)
    if (r.tracker == run.config.trackers.front().name && r.skip == run.config.skips.front())
      designated.emplace_back(r.designated_px, cv::Scalar(0, 255, 255));
  if (auto ok = WritePngAtomically(out_dir / "designation.png", WithCrosses(run.first_left, designated)); !ok)
    return ok;
  std::vector<std::string> names;
  for (const auto& t : run.config.trackers) names.push_back(t.name);
  for (const auto& p : run.config.peers) names.push_back(p.name);
  for (const auto& name : names) {
    std::vector<std::pair<core::Vec2, cv::Scalar>> finals;
    for (const auto& r : run.runs) {
      if (r.tracker != name || r.skip != run.config.skips.front() || r.updates.empty()) continue;
      finals.emplace_back(r.updates.back().left_px, r.tracked ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255));
    }
    const auto path = out_dir / fmt::format("final_{}.png", name);
    if (auto ok = WritePngAtomically(path, WithCrosses(run.final_left, finals)); !ok) return ok;
  }
  if (run.subframe_strip.empty()) return {};
  return WritePngAtomically(out_dir / "subframes.png", run.subframe_strip);
}

}  // namespace

std::string RoverSummaryJson(const RoverRun& run) {
  nlohmann::json j;
  j["kind"] = "rover";
  j["name"] = run.config.name;
  j["motion"] = ToString(run.config.motion);
  j["stops"] = run.stops;
  j["render_ms_per_stereo_pair"] = run.render_ms_per_pair;
  j["slip_pct"] = {{"mean", run.slip_pct_mean}, {"max", run.slip_pct_max}};
  j["pose_estimator"] = ToString(run.config.pose_estimator);
  if (run.config.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry)
    j["vo_cameras"] = ToString(run.config.vo_cameras), j["vo_step_m"] = run.config.vo_step_m;
  j["wheel"] = {{"travelled_m", run.travelled_m}, {"drift_pct", run.wheel_drift_pct}};
  if (run.config.pose_estimator == RoverConfig::PoseEstimator::kVisualOdometry) {
    j["vo"] = {{"drift_pct", run.odometry_drift_pct},
               {"steps", run.vo_steps},
               {"converged", run.vo_converged},
               {"failures", run.vo_failures},
               {"ms_per_step_mean", run.vo_ms_mean}};
  } else {
    j["estimate"] = {{"drift_pct", run.odometry_drift_pct}};
  }
  j["exposure"] = {{"bit_depth", run.config.navcam.bit_depth},
                   {"subframe_control", run.config.navcam.subframe_exposure},
                   {"electrons_per_radiance", run.exposure_electrons_per_radiance},
                   {"subframe_fraction", run.subframe_fraction}};
  j["faults"] = nlohmann::json::array();
  for (const auto& f : run.config.faults)
    j["faults"].push_back({{"kind", ToString(f.kind)}, {"first_stop", f.first_stop}, {"last_stop", f.last_stop}});
  j["tracked_note"] =
      "never FAILED and the final 2-D estimate within 1 cm, on the target surface, of the true projection";
  j["table"] = nlohmann::json::array();
  for (const auto& r : run.table) {
    j["table"].push_back({{"tracker", r.tracker},
                          {"peer", r.peer},
                          {"step_pct", r.step_pct},
                          {"step_deg", r.step_deg},
                          {"targets", r.targets},
                          {"tracked", r.tracked},
                          {"boundary_targets", r.boundary_targets},
                          {"boundary_tracked", r.boundary_tracked},
                          {"final_error_cm_mean", r.final_error_cm_mean},
                          {"final_error_cm_max", r.final_error_cm_max},
                          {"ms_per_update_mean", r.ms_per_update_mean},
                          {"normal_while_off_5px", r.normal_while_off}});
  }
  j["ms_per_update"] = {{"mean", run.ms_per_update_mean},
                        {"std", run.ms_per_update_std},
                        {"scope", "homing's configurations: one update (warp, NCC, affine if on, point stereo, 3-D)"}};
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteRoverOutputs(const RoverRun& run, const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "summary.json", RoverSummaryJson(run)); !ok) return ok;
  std::string targets =
      "tracker,peer,step_pct,step_deg,target,boundary,tracked,failed,updates,final_error_px,final_error_cm,"
      "final_3d_error_cm\n";
  std::string frames =
      "tracker,step_pct,target," + FrameCsvHeader() +
      ",left_px_x,left_px_y,true_px_x,true_px_y,predicted_px_x,predicted_px_y,ncc_score,stereo_score,scale,roll_deg,"
      "loss\n";
  for (const auto& r : run.runs) {
    targets += fmt::format("{},{},{:.2f},{:.1f},{},{},{},{},{},{:.3f},{:.3f},{:.3f}\n", r.tracker, r.peer ? 1 : 0,
                           r.step_pct, r.step_deg, r.target, r.boundary ? 1 : 0, r.tracked ? 1 : 0, r.failed ? 1 : 0,
                           r.updates.size(), r.final_error_px, r.final_error_cm, r.final_3d_error_cm);
    for (std::size_t i = 0; i < r.frames.size() && i < r.updates.size(); ++i) {
      const auto& u = r.updates[i];
      const core::Vec2 t = i < r.truth_px.size() ? r.truth_px[i] : core::Vec2(-1, -1);
      frames +=
          fmt::format("{},{:.2f},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.4f},{:.4f},{:.4f},{:.3f},\"{}\"\n",
                      r.tracker, r.step_pct, r.target, FrameCsvColumns(r.frames[i]), u.left_px.x(), u.left_px.y(),
                      t.x(), t.y(), u.predicted_px.x(), u.predicted_px.y(), u.ncc_score, u.stereo_score, u.scale,
                      u.roll_rad / core::kDeg, u.loss);
    }
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "targets.csv", targets); !ok) return ok;
  if (auto ok = core::WriteFileAtomically(out_dir / "frames.csv", frames); !ok) return ok;
  return WriteRoverImages(run, out_dir);
}

}  // namespace homing::scenarios
