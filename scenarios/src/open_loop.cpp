#include "homing/scenarios/open_loop.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_io.hpp"
#include "homing/core/look_at.hpp"
#include "homing/models/satellite.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/scenarios/overlay.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/edge_tracker.hpp"
#include "run_summary.hpp"

namespace homing::scenarios {
namespace {

using core::kDeg;
using core::SE3;
using core::Vec3;

}  // namespace

std::expected<void, std::string> OpenLoopConfig::Validate() const {
  if (!(rate_hz > 0)) return std::unexpected(fmt::format("rate_hz must be positive (got {})", rate_hz));
  if (!(speed_m_s > 0)) return std::unexpected(fmt::format("speed_m_s must be positive (got {})", speed_m_s));
  if (!(start_distance_m >= flyaround_distance_m && flyaround_distance_m >= final_distance_m &&
        final_distance_m > 0.06)) {
    return std::unexpected(
        std::string("distances must satisfy start_distance_m >= flyaround_distance_m >= final_distance_m > 0.06 "
                    "(outside the bus)"));
  }
  if (configuration != "C1" && configuration != "C2") {
    return std::unexpected(fmt::format("configuration must be C1 or C2 (got '{}')", configuration));
  }
  if (supersampling < 1 || supersampling > 8)
    return std::unexpected(fmt::format("supersampling must be 1..8 (got {})", supersampling));
  if (max_frames < 0) return std::unexpected(fmt::format("max_frames must be >= 0 (got {})", max_frames));
  if (pyramid_levels < 0 || pyramid_levels > 4)
    return std::unexpected(fmt::format("tracker.pyramid_levels must be 0..4 (got {})", pyramid_levels));
  return {};
}

std::optional<TrajectoryPoint> OpenLoopTrajectory(const OpenLoopConfig& c, double t) {
  const double theta0 = c.approach_angle_deg * kDeg;
  const double t1 = (c.start_distance_m - c.flyaround_distance_m) / c.speed_m_s;
  const double t2 = c.flyaround_distance_m * std::abs(theta0) / c.speed_m_s;
  const double t3 = (c.flyaround_distance_m - c.final_distance_m) / c.speed_m_s;
  auto at = [&](double d, double theta) {
    return core::LookAt(d * Vec3(std::sin(theta), 0.0, std::cos(theta)), Vec3::Zero(), Vec3(0, 1, 0)).Inverse();
  };
  if (t < 0) return std::nullopt;
  if (t <= t1) return TrajectoryPoint{at(c.start_distance_m - c.speed_m_s * t, theta0), "first_translation"};
  if (t <= t1 + t2) {
    const double s = t2 > 0 ? (t - t1) / t2 : 1.0;
    return TrajectoryPoint{at(c.flyaround_distance_m, theta0 * (1.0 - s)), "fly_around"};
  }
  if (t <= t1 + t2 + t3)
    return TrajectoryPoint{at(c.flyaround_distance_m - c.speed_m_s * (t - t1 - t2), 0.0), "final_translation"};
  return std::nullopt;
}

std::expected<OpenLoopWorld, core::Error> OpenLoopWorld::Create(const OpenLoopConfig& c) {
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  OpenLoopWorld w;
  w.config_ = c;
  w.params_.wing_angle_rad = c.wing_angle_deg * kDeg;
  auto scene = models::BuildSatelliteScene(w.params_);
  if (!scene) return std::unexpected(core::Error::Internal(scene.error()));
  w.scene_ = std::make_shared<const models::RayScene>(std::move(*scene));
  w.camera_ = models::SpaceScaling{}.LabCamera();
  if (!c.camera_file.empty()) {
    auto camera = core::ReadCamera(c.camera_file);
    if (!camera) return std::unexpected(core::Error::BadInput(camera.error()));
    w.camera_ = *camera;
  }
  sim::RenderOptions ro;
  ro.supersampling = c.supersampling;
  ro.mli_roughness = static_cast<float>(c.mli_roughness);
  w.renderer_ = std::make_shared<const sim::Renderer>(w.camera_, ro);
  w.schedule_ = c.lighting;
  if (w.schedule_.entries.empty()) w.schedule_.entries.push_back({0.0, NominalSun()});
  return w;
}

int OpenLoopWorld::Render(int k, const core::SE3& cMo, sim::RenderOutput& out) const {
  const double t = k / config_.rate_hz;
  const int light = schedule_.IndexAt(t);
  sim::SensorModel sensor;
  sensor.seed = config_.seed;
  sensor.frame_index = static_cast<std::uint64_t>(k);
  sensor.read_noise_electrons = config_.read_noise_electrons;
  sensor.shot_noise = config_.shot_noise;
  renderer_->Render(*scene_, cMo.Inverse(), schedule_.entries[light].lighting, sensor, out);
  return light;
}

std::expected<OpenLoopRun, core::Error> RunOpenLoop(const OpenLoopConfig& c, const std::filesystem::path& video_path) {
  auto world = OpenLoopWorld::Create(c);
  if (!world) return std::unexpected(world.error());
  const models::SatelliteParams& p = world->params();
  const core::Camera& camera = world->camera();
  tracker::edge::EdgeTrackerConfig tc;
  tc.levels = c.configuration == "C1"
                  ? tracker::edge::PresetC1(models::BuildSatelliteDetailedModel(p))
                  : tracker::edge::PresetC2(models::BuildSatelliteFarModel(p), models::BuildSatelliteNearModel(p));
  for (auto& level : tc.levels) {
    level.modalities = c.modalities;
    level.klt = c.klt;
  }
  tc.constant_velocity = c.constant_velocity;
  tc.pyramid_levels = c.pyramid_levels;
  auto tracker = tracker::edge::EdgeTracker::Create(tc, camera, &world->scene());
  if (!tracker) return std::unexpected(core::Error::BadInput(tracker.error()));
  const sim::LightingSchedule& schedule = world->lighting();
  std::optional<OverlayVideo> video;
  if (!video_path.empty()) {
    auto v = OverlayVideo::Open(video_path, c.rate_hz, cv::Size(640, 480));
    if (!v) return std::unexpected(core::Error::Io(v.error()));
    video.emplace(std::move(*v));
  }
  OpenLoopRun run{c, {}, 0};
  sim::RenderOutput buffers;
  std::string last_model;
  int last_light = -1;
  for (int k = 0; c.max_frames == 0 || k < c.max_frames; ++k) {
    const double t = k / c.rate_hz;
    const auto point = OpenLoopTrajectory(c, t);
    if (!point) break;
    if (k == 0) {
      tracker->Initialize(SE3::Exp((core::Twist() << c.initial_error_m, -c.initial_error_m, 0, 0, 0, 0).finished()) *
                          point->cMo);
    }
    const int light = schedule.IndexAt(t);
    if (light != last_light && c.switch_models_on_light_change && c.configuration == "C2") {
      // Seed 004 IV.C.3: in low light the panels vanish and the antennas carry the
      // tracking, so the near model (index 1) is used; in good light the distance decides.
      double sun = 0.0;
      for (const auto& s : schedule.entries[light].lighting.suns) sun += s.irradiance;
      if (sun < 0.3) {
        tracker->ForceLevel(1);
      } else {
        tracker->ReleaseLevel();
      }
    }
    last_light = light;
    world->Render(k, point->cMo, buffers);
    const auto t0 = std::chrono::steady_clock::now();
    const tracker::edge::EdgeTrackResult r = tracker->Track(buffers.image);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    OpenLoopFrame f;
    f.t_s = t;
    f.phase = point->phase;
    f.distance_m = point->cMo.translation().norm();
    f.model = r.model;
    f.cMo_true = point->cMo;
    f.cMo_est = r.cMo;
    const Vec3 dt = r.cMo.translation() - point->cMo.translation();
    for (int i = 0; i < 3; ++i) f.err_pct[i] = 100.0 * dt[i] / f.distance_m;
    const Vec3 tu = core::LogSO3(r.cMo.rotation() * point->cMo.rotation().transpose()) / kDeg;
    for (int i = 0; i < 3; ++i) f.err_deg[i] = tu[i];
    for (int i = 0; i < 6; ++i) f.cov_diag[i] = r.covariance(i, i);
    f.sites = r.sites;
    f.found = r.found;
    f.klt_points = r.klt_points;
    f.tracked = r.target_found;
    f.state = std::string(core::ToString(r.status.state));
    f.track_ms = ms;
    if (!last_model.empty() && r.model != last_model) ++run.model_switches;
    last_model = r.model;
    if (video) {
      cv::Mat canvas = ToBgr8(buffers.image);
      DrawEdgeModel(canvas, tracker->modality(r.level), r.cMo, cv::Scalar(255, 200, 0));
      DrawSites(canvas, tracker->modality(r.level).sites());
      DrawCaption(canvas, fmt::format("t {:.1f} s  d {:.3f} m  {}  {}  {}  err {:.3f}% {:.3f}% {:.3f}% {:.2f} deg", t,
                                      f.distance_m, f.phase, f.model, f.state, f.err_pct[0], f.err_pct[1], f.err_pct[2],
                                      tu.norm()));
      video->Write(canvas);
    }
    run.frames.push_back(f);
  }
  if (video) {
    if (auto ok = video->Close(); !ok) return std::unexpected(core::Error::Io(ok.error()));
  }
  return run;
}

std::string OpenLoopSummaryJson(const OpenLoopRun& run) {
  std::vector<double> e[6], ms;
  int tracked = 0;
  for (const auto& f : run.frames) {
    for (int i = 0; i < 3; ++i) e[i].push_back(f.err_pct[i]), e[3 + i].push_back(f.err_deg[i]);
    ms.push_back(f.track_ms);
    tracked += f.tracked;
  }
  nlohmann::json j;
  j["kind"] = "open_loop";
  j["name"] = run.config.name;
  j["configuration"] = run.config.configuration;
  j["frames"] = run.frames.size();
  j["tracked_frames"] = tracked;
  j["model_switches"] = run.model_switches;
  j["error"] = PoseErrorJson(e);
  const nlohmann::json m = StatsJson(ms, false);
  j["ms_per_frame"] = {{"mean", m["mean"]}, {"std", m["sd"]}};
  j["error_note"] =
      "position: |error| in the camera frame as % of the camera-target distance; rotation: |theta-u| per axis";
  if (!run.frames.empty()) {
    const models::SpaceScaling s;
    j["space_range_m"] = {s.ToSpaceDistance(run.frames.front().distance_m),
                          s.ToSpaceDistance(run.frames.back().distance_m)};
  }
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteOpenLoopOutputs(const OpenLoopRun& run, const std::filesystem::path& out_dir) {
  std::string csv =
      "t_s,phase,distance_m,model,tracked,state,sites,found,gt_tx,gt_ty,gt_tz,gt_tux,gt_tuy,gt_tuz,est_tx,est_ty,est_"
      "tz,"
      "est_tux,est_tuy,est_tuz,err_x_pct,err_y_pct,err_z_pct,err_rx_deg,err_ry_deg,err_rz_deg,var_vx,var_vy,var_vz,"
      "var_wx,var_wy,var_wz,ms\n";
  for (const auto& f : run.frames) {
    const Vec3 gt = f.cMo_true.translation(), gtu = f.cMo_true.ThetaU();
    const Vec3 es = f.cMo_est.translation(), etu = f.cMo_est.ThetaU();
    csv += fmt::format("{:.4f},{},{:.6f},{},{},{},{},{},", f.t_s, f.phase, f.distance_m, f.model, f.tracked ? 1 : 0,
                       f.state, f.sites, f.found);
    csv += fmt::format("{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},", gt.x(), gt.y(), gt.z(), gtu.x(), gtu.y(), gtu.z());
    csv += fmt::format("{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},", es.x(), es.y(), es.z(), etu.x(), etu.y(), etu.z());
    csv += fmt::format("{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},", f.err_pct[0], f.err_pct[1], f.err_pct[2],
                       f.err_deg[0], f.err_deg[1], f.err_deg[2]);
    csv += fmt::format("{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3f}\n", f.cov_diag[0], f.cov_diag[1],
                       f.cov_diag[2], f.cov_diag[3], f.cov_diag[4], f.cov_diag[5], f.track_ms);
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "frames.csv", csv); !ok) return ok;
  return core::WriteFileAtomically(out_dir / "summary.json", OpenLoopSummaryJson(run));
}

}  // namespace homing::scenarios
