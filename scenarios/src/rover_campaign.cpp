#include "homing/scenarios/rover_campaign.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "homing/core/atomic_file.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"
#include "rover_rig.hpp"
#include "run_summary.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec2;
using core::Vec3;

// One stop of the data set: what the tracker gets (images, models placed by the pose
// estimate) and, for scoring only, the truth.
struct DataStop {
  tracker::target::StereoStop stop;
  core::CahvorCamera left_true;
  double commanded_since_last_m = 0.0;
  double distance_m = 0.0;  // true rover-rock distance
};

struct DataSet {
  std::vector<DataStop> stops;
  double render_ms_per_pair = 0.0;
};

// Seed 001 5.1's drive: straight at the rock in steps of step_fraction of the remaining
// (estimated) distance, a stereo pair at each stop with the mast aimed through the pose
// estimate at the rock's centre, which the script is given as a 3-D site-frame
// designation (the data set is collected once for every configuration; no tracker steers
// it). The pose estimate: odometry, with pitch and roll from the IMU simulated from the
// truth (gravity is observable at a stop).
std::expected<DataSet, core::Error> CollectStraight(const RoverCampaignConfig& c, const sim::RoverWorld& world,
                                                    const NavcamRig& rig) {
  const sim::Renderer renderer(core::Camera(rig.pinhole()), {.supersampling = c.navcam.supersampling});
  const Vec3 rock = world.RockCentre(c.target_rock);
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> slip(0.0, c.slip_sigma), heading(0.0, c.heading_sigma_deg * core::kDeg);
  double x = rock.x() - c.start_distance_m, y = rock.y(), psi = 0.0;  // truth
  const double psi_est = 0.0;                                         // commanded: straight
  SE3 sMr_est = world.SettledPose(x, y, psi);                         // the pose estimate starts exact
  DataSet data;
  double commanded = 0.0, render_ms = 0.0;
  sim::RenderOutput buffers;
  for (int k = 0; k < 200; ++k) {
    const SE3 sMr_true = world.SettledPose(x, y, psi);
    const auto angles = rig.Point(sMr_est, rock);
    if (!angles) return std::unexpected(core::Error::Internal("mast pointing: " + angles.error()));
    auto models = rig.Models(sMr_est, *angles);
    auto truth = rig.Models(sMr_true, *angles);
    if (!models || !truth) return std::unexpected(core::Error::Internal("camera models"));
    const auto t0 = std::chrono::steady_clock::now();
    auto [left, right] = rig.Render(renderer, world, sMr_true, *angles, c.seed, k, buffers);
    render_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double distance = (rock - sMr_true.translation()).head<2>().norm();
    DataStop stop;
    stop.stop = {left, right, models->first, models->second};
    stop.left_true = truth->first, stop.commanded_since_last_m = commanded, stop.distance_m = distance;
    data.stops.push_back(std::move(stop));
    const double estimated = (rock - sMr_est.translation()).head<2>().norm();
    if (estimated <= c.end_distance_m + 1e-9) break;
    const double step = std::min(c.step_fraction * estimated, estimated - c.end_distance_m);
    // Truth: slip along track and a heading error; the estimate: odometry with the
    // IMU's attitude (pitch and roll measured from gravity).
    const double turn = heading(rng);
    x += step * (1.0 - slip(rng)) * std::cos(psi + turn), y += step * std::sin(psi + turn), psi += turn;
    const SE3 next_true = world.SettledPose(x, y, psi);
    const Vec3 t_est = sMr_est.translation() + sMr_est.rotation() * Vec3(step, 0, 0);
    sMr_est = SE3(next_true.rotation() * core::ExpSO3(Vec3(0, 0, psi_est - psi)), t_est);
    commanded = step;
  }
  data.render_ms_per_pair = render_ms / data.stops.size();
  return data;
}

// Seed 001 Fig. 7: targets on the rock's face in two lines of equal spacing, picked in
// the first left image; each one's 3-D point by ray casting (truth, for scoring) and its
// designated pixel. A candidate whose template would overlap the rock's boundary is
// skipped (the seed's operating guideline).
struct Target {
  Vec2 designated_px;
  Vec3 p_s;
};
std::vector<Target> PickTargets(const RoverCampaignConfig& c, const sim::RoverWorld& world, const DataStop& first,
                                int template_px) {
  const core::CahvorCamera& cam = first.left_true;
  const auto centre = cam.Project(world.RockCentre(c.target_rock));
  if (!centre) return {};
  const double radius_px = c.navcam.FocalPx() * c.world.rocks[c.target_rock].rock.radii_m.y() / first.distance_m;
  auto on_rock = [&](const Vec2& px) -> std::optional<Vec3> {
    const auto ray = cam.Unproject(px);
    if (!ray) return std::nullopt;
    const auto hit = world.Intersect(ray->origin, ray->direction);
    if (!hit || hit->rock != c.target_rock) return std::nullopt;
    return hit->p_s;
  };
  const double h = 0.5 * template_px + 2.0;
  std::vector<Target> out;
  for (int line = 0; line < 2; ++line) {
    const int wanted = line == 0 ? (c.targets + 1) / 2 : c.targets / 2;
    const double v = centre->pixel.y() + (line == 0 ? -0.12 : 0.18) * radius_px;
    std::vector<Target> valid;  // a fine sweep across the face, then evenly spaced picks
    for (int i = 0; i <= 200; ++i) {
      const Vec2 px(centre->pixel.x() + radius_px * (-0.9 + 1.8 * i / 200.0), v);
      auto p = on_rock(px);
      for (const Vec2& d : {Vec2(h, h), Vec2(-h, h), Vec2(h, -h), Vec2(-h, -h)})
        p = p && on_rock(px + d) ? p : std::nullopt;
      if (p) valid.push_back({px, *p});
    }
    for (int j = 0; j < wanted && !valid.empty(); ++j) {  // the central 70 % of the face, evenly
      const double f = wanted == 1 ? 0.5 : 0.15 + 0.7 * j / (wanted - 1);
      out.push_back(valid[static_cast<std::size_t>(std::lround(f * (valid.size() - 1)))]);
    }
  }
  return out;
}

// One target through one subsequence of the data set, as a kind of the one frame loop:
// frame k is the update at stop order[k + 1] (order[0] is the designation).
struct TargetRunKind {
  const DataSet& data;
  const std::vector<int>& order;
  const Target& target;
  std::vector<tracker::target::VisualTargetUpdate>& updates;

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::target::VisualTargetTracker& t) {
    if (k + 1 >= static_cast<int>(order.size())) return std::nullopt;
    double driven = 0.0;  // the odometry's distance since the last update
    for (int j = order[k] + 1; j <= order[k + 1]; ++j) driven += data.stops[j].commanded_since_last_m;
    t.Drove(driven);
    AcquiredFrame f;
    f.image = data.stops[order[k + 1]].stop.left;
    f.t_s = k + 1;
    f.source_index = order[k + 1];
    // The truth in the true left camera's frame, as the update's p_c is in the estimated one.
    f.cMo_true =
        SE3(core::Mat3::Identity(), tracker::target::PointInCamera(data.stops[order[k + 1]].left_true, target.p_s));
    return f;
  }
  tracker::target::VisualTargetUpdate Track(tracker::target::VisualTargetTracker& t, const AcquiredFrame& f) {
    updates.push_back(t.Update(data.stops[f.source_index].stop));
    return updates.back();
  }
  std::expected<bool, core::Error> Act(int, tracker::target::VisualTargetTracker&,
                                       const tracker::target::VisualTargetUpdate& u, const FrameRecord&) {
    return u.status.state != core::TrackerState::kFailed;  // FAILED stays failed: the run is over
  }
};

// Seed 001 5.1: skipping N images makes the step 1 - (1 - f)^(N + 1) of the distance.
double StepPct(const RoverCampaignConfig& c, int skip) {
  return 100.0 * (1.0 - std::pow(1.0 - c.step_fraction, skip + 1));
}

std::vector<int> StopOrder(int stops, int skip) {
  std::vector<int> order;
  for (int i = 0; i < stops; i += skip + 1) order.push_back(i);
  if (order.back() != stops - 1) order.push_back(stops - 1);  // always score at the final stop
  return order;
}

RoverTargetRun RunTarget(const RoverCampaignConfig& c, const DataSet& data, const RoverTrackerConfig& cfg, int skip,
                         int index, const Target& target) {
  RoverTargetRun run;
  run.tracker = cfg.name, run.skip = skip, run.target = index, run.designated_px = target.designated_px;
  run.step_pct = StepPct(c, skip);
  const std::vector<int> order = StopOrder(static_cast<int>(data.stops.size()), skip);
  auto tracker = tracker::target::VisualTargetTracker::Designate(data.stops[0].stop, target.designated_px, cfg.params);
  if (!tracker) {
    run.failed = true;
    run.designation_error = tracker.error();
    return run;
  }
  TargetRunKind kind{data, order, target, run.updates};
  auto frames = RunTrackingLoop(kind, *tracker);
  if (frames) run.frames = std::move(*frames);
  if (run.updates.empty()) return run;
  for (std::size_t i = 0; i < run.updates.size(); ++i) {
    const auto px = data.stops[order[i + 1]].left_true.Project(target.p_s);
    run.truth_px.push_back(px ? px->pixel : core::Vec2(-1, -1));
  }
  const auto& last = run.updates.back();
  run.failed = last.status.state == core::TrackerState::kFailed;
  const DataStop& final_stop = data.stops[order[run.updates.size()]];
  const auto truth_px = final_stop.left_true.Project(target.p_s);
  if (!truth_px) return run;
  const double range_m = (target.p_s - final_stop.left_true.cahv.C).norm();
  run.final_error_px = (last.left_px - truth_px->pixel).norm();
  run.final_error_cm = 100.0 * run.final_error_px * range_m / c.navcam.FocalPx();
  run.final_3d_error_cm = 100.0 * (last.p_c - tracker::target::PointInCamera(final_stop.left_true, target.p_s)).norm();
  run.tracked = !run.failed && run.final_error_cm <= 1.0;  // seed 000 section 3
  return run;
}

std::vector<RoverTableRow> Table(const RoverCampaignConfig& c, const std::vector<RoverTargetRun>& runs) {
  std::vector<RoverTableRow> rows;
  for (const auto& t : c.trackers) {
    for (int skip : c.skips) {
      RoverTableRow row;
      row.tracker = t.name, row.step_pct = StepPct(c, skip);
      for (const auto& r : runs) {
        if (r.tracker != t.name || r.skip != skip) continue;
        ++row.targets;
        if (!r.tracked) continue;
        ++row.tracked;
        row.final_error_cm_mean += r.final_error_cm;
        row.final_error_cm_max = std::max(row.final_error_cm_max, r.final_error_cm);
      }
      if (row.tracked > 0) row.final_error_cm_mean /= row.tracked;
      rows.push_back(row);
    }
  }
  return rows;
}

// Seed 001 Fig. 15/17: the 161x161 subframe around the tracked point at every update of
// one run, side by side, the 21x21 window drawn.
cv::Mat SubframeStrip(const DataSet& data, const std::vector<RoverTargetRun>& runs, const std::string& tracker) {
  const auto run = std::find_if(runs.begin(), runs.end(), [&](const RoverTargetRun& r) {
    return r.tracker == tracker && r.skip == 0 && r.target == 0;
  });
  if (run == runs.end() || run->updates.empty()) return {};
  constexpr int kSide = 161, kMax = 12;
  const int n = std::min<int>(kMax, static_cast<int>(run->updates.size()));
  cv::Mat strip(kSide, n * (kSide + 4), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < n; ++i) {
    const std::size_t u = i * (run->updates.size() - 1) / std::max(1, n - 1);
    const cv::Mat& image = data.stops[u + 1].stop.left;
    const core::Vec2& px = run->updates[u].left_px;
    cv::Mat sub, grey, colour;
    cv::getRectSubPix(image, cv::Size(kSide, kSide), cv::Point2f(float(px.x()), float(px.y())), sub);
    sub.convertTo(grey, CV_8U, 255.0);
    cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
    cv::rectangle(colour, cv::Rect(kSide / 2 - 10, kSide / 2 - 10, 21, 21), cv::Scalar(0, 255, 0));
    colour.copyTo(strip(cv::Rect(i * (kSide + 4), 0, kSide, kSide)));
  }
  return strip;
}

}  // namespace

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
  // homing's best: the flown tracker plus the affine stage against the original templates.
  RoverTrackerConfig best = out[2];
  best.name = "flown_affine";
  best.params.affine_refinement = true;
  out.push_back(best);
  return out;
}

std::expected<RoverCampaignRun, core::Error> RunRoverCampaign(const RoverCampaignConfig& config) {
  RoverCampaignConfig c = config;
  if (c.trackers.empty()) c.trackers = DefaultRoverTrackers();
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  auto world = sim::RoverWorld::Create(c.world);
  if (!world) return std::unexpected(core::Error::BadInput("world: " + world.error()));
  const NavcamRig rig(c.navcam);
  auto data = CollectStraight(c, *world, rig);
  if (!data) return std::unexpected(data.error());
  RoverCampaignRun out;
  out.config = c, out.stops = static_cast<int>(data->stops.size()), out.render_ms_per_pair = data->render_ms_per_pair;
  const std::vector<Target> targets =
      PickTargets(c, *world, data->stops.front(), c.trackers.front().params.template_px);
  if (static_cast<int>(targets.size()) < c.targets) {
    return std::unexpected(core::Error::BadInput(fmt::format("only {} of {} targets fit on rock {} in the first image",
                                                             targets.size(), c.targets, c.target_rock)));
  }
  std::vector<double> ms;
  for (const auto& t : c.trackers)
    for (int skip : c.skips)
      for (std::size_t i = 0; i < targets.size(); ++i) {
        out.runs.push_back(RunTarget(c, *data, t, skip, static_cast<int>(i), targets[i]));
        for (const auto& f : out.runs.back().frames) ms.push_back(f.track_ms);
      }
  out.table = Table(c, out.runs);
  out.first_left = data->stops.front().stop.left, out.final_left = data->stops.back().stop.left;
  out.subframe_strip = SubframeStrip(*data, out.runs, c.trackers.back().name);
  const nlohmann::json stats = StatsJson(ms, false);
  out.ms_per_update_mean = stats["mean"], out.ms_per_update_std = stats["sd"];
  return out;
}

std::expected<void, std::string> RoverCampaignConfig::Validate() const {
  if (auto ok = world.Validate(); !ok) return std::unexpected("world." + ok.error());
  if (target_rock < 0 || target_rock >= static_cast<int>(world.rocks.size())) {
    return std::unexpected(
        fmt::format("targets.rock must index world.rocks (got {} of {})", target_rock, world.rocks.size()));
  }
  if (!(end_distance_m > 0.5 && start_distance_m > end_distance_m && start_distance_m < 0.45 * world.terrain.size_m)) {
    return std::unexpected(
        fmt::format("motion: need 0.5 < end_distance_m < start_distance_m < 0.45 terrain size (got {}, {})",
                    end_distance_m, start_distance_m));
  }
  if (!(step_fraction > 0.005 && step_fraction < 0.5)) {
    return std::unexpected(fmt::format("motion.step_fraction must be in (0.005, 0.5) (got {})", step_fraction));
  }
  if (skips.empty()) return std::unexpected(std::string("motion.skips must not be empty"));
  for (int s : skips)
    if (s < 0 || s > 20) return std::unexpected(fmt::format("motion.skips must be in [0, 20] (got {})", s));
  if (targets < 1 || targets > 100)
    return std::unexpected(fmt::format("targets.count must be in [1, 100] (got {})", targets));
  if (!(slip_sigma >= 0.0 && slip_sigma < 0.5) || !(heading_sigma_deg >= 0.0 && heading_sigma_deg < 10.0)) {
    return std::unexpected(std::string("motion.slip_sigma must be in [0, 0.5), heading_sigma_deg in [0, 10)"));
  }
  if (navcam.width_px < 64 || navcam.height_px < 64 || navcam.width_px > 8192 || navcam.height_px > 8192 ||
      !(navcam.FocalPx() > 10.0) || !(navcam.baseline_m > 0.0) || navcam.supersampling < 1 ||
      navcam.supersampling > 4) {
    return std::unexpected(
        std::string("navcam: size in [64, 8192] px, focal length > 10 px, baseline > 0, supersampling in [1, 4]"));
  }
  for (const auto& t : trackers) {
    if (auto ok = t.params.Validate(); !ok) return std::unexpected(fmt::format("trackers.{}: {}", t.name, ok.error()));
  }
  return {};
}

namespace {

cv::Mat WithCrosses(const cv::Mat& grey32, const std::vector<std::pair<core::Vec2, cv::Scalar>>& crosses) {
  cv::Mat grey, colour;
  grey32.convertTo(grey, CV_8U, 255.0);
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  for (const auto& [px, colour_bgr] : crosses) {
    cv::drawMarker(colour, cv::Point(int(std::lround(px.x())), int(std::lround(px.y()))), colour_bgr, cv::MARKER_CROSS,
                   9, 1);
  }
  return colour;
}

std::expected<void, std::string> WriteRoverImages(const RoverCampaignRun& run, const std::filesystem::path& out_dir) {
  if (run.first_left.empty()) return {};
  std::vector<std::pair<core::Vec2, cv::Scalar>> designated;
  for (const auto& r : run.runs)
    if (r.tracker == run.config.trackers.front().name && r.skip == run.config.skips.front())
      designated.emplace_back(r.designated_px, cv::Scalar(0, 255, 255));
  if (auto ok = WritePngAtomically(out_dir / "designation.png", WithCrosses(run.first_left, designated)); !ok)
    return ok;
  for (const auto& t : run.config.trackers) {
    std::vector<std::pair<core::Vec2, cv::Scalar>> finals;
    for (const auto& r : run.runs) {
      if (r.tracker != t.name || r.skip != run.config.skips.front() || r.updates.empty()) continue;
      finals.emplace_back(r.updates.back().left_px, r.tracked ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255));
    }
    const auto path = out_dir / fmt::format("final_{}.png", t.name);
    if (auto ok = WritePngAtomically(path, WithCrosses(run.final_left, finals)); !ok) return ok;
  }
  if (run.subframe_strip.empty()) return {};
  return WritePngAtomically(out_dir / "subframes.png", run.subframe_strip);
}

}  // namespace

std::string RoverCampaignSummaryJson(const RoverCampaignRun& run) {
  nlohmann::json j;
  j["kind"] = "rover";
  j["name"] = run.config.name;
  j["motion"] = "straight";
  j["stops"] = run.stops;
  j["render_ms_per_stereo_pair"] = run.render_ms_per_pair;
  j["tracked_note"] =
      "never FAILED and the final 2-D estimate within 1 cm, on the target surface, of the true projection";
  j["table"] = nlohmann::json::array();
  for (const auto& r : run.table) {
    j["table"].push_back({{"tracker", r.tracker},
                          {"step_pct", r.step_pct},
                          {"targets", r.targets},
                          {"tracked", r.tracked},
                          {"final_error_cm_mean", r.final_error_cm_mean},
                          {"final_error_cm_max", r.final_error_cm_max}});
  }
  j["ms_per_update"] = {{"mean", run.ms_per_update_mean}, {"std", run.ms_per_update_std}};
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteRoverCampaignOutputs(const RoverCampaignRun& run,
                                                           const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "summary.json", RoverCampaignSummaryJson(run)); !ok) return ok;
  std::string targets =
      "tracker,step_pct,target,tracked,failed,updates,final_error_px,final_error_cm,final_3d_error_cm\n";
  std::string frames =
      "tracker,step_pct,target," + FrameCsvHeader() +
      ",left_px_x,left_px_y,true_px_x,true_px_y,predicted_px_x,predicted_px_y,ncc_score,stereo_score,scale,roll_deg,"
      "loss\n";
  for (const auto& r : run.runs) {
    targets +=
        fmt::format("{},{:.2f},{},{},{},{},{:.3f},{:.3f},{:.3f}\n", r.tracker, r.step_pct, r.target, r.tracked ? 1 : 0,
                    r.failed ? 1 : 0, r.updates.size(), r.final_error_px, r.final_error_cm, r.final_3d_error_cm);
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
