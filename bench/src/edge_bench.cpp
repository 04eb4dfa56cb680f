#include "homing/bench/edge_bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "homing/core/atomic_file.hpp"
#include "homing/core/percentile.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/scenarios/rendezvous_world.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "homing/visp/mb_tracker.hpp"

namespace homing::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct PoseScore {
  std::vector<double> ms, err_t_mm, err_r_deg;
  int tracked = 0;  // frames within 1 % of the distance and 2 deg of the truth

  void Add(double ms_frame, const core::SE3& est, const core::SE3& truth) {
    ms.push_back(ms_frame);
    const double et = (est.translation() - truth.translation()).norm();
    const double er = core::LogSO3(est.rotation() * truth.rotation().transpose()).norm() * 180.0 / std::numbers::pi;
    err_t_mm.push_back(1e3 * et);
    err_r_deg.push_back(er);
    tracked += std::isfinite(et) && et < 0.01 * truth.translation().norm() && er < 2.0;
  }
  static double Mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += std::isfinite(x) ? x : 1e9;
    return v.empty() ? 0.0 : s / v.size();
  }
  // The latency's tail over the frames: the 50th, 95th and 99th percentile and the worst.
  nlohmann::json Percentiles() const {
    if (ms.empty()) return {};
    std::vector<double> v = ms;
    std::sort(v.begin(), v.end());
    auto at = [&](double p) { return core::NearestRankPercentile(v, p); };
    return {{"p50", at(50)}, {"p95", at(95)}, {"p99", at(99)}, {"max", v.back()}, {"first", ms.front()}};
  }
  nlohmann::json Json() const {
    return {{"ms_per_frame", Mean(ms)},
            {"ms_percentiles", Percentiles()},
            {"err_t_mm_mean", Mean(err_t_mm)},
            {"err_r_deg_mean", Mean(err_r_deg)},
            {"tracked", tracked}};
  }
};

// ViSP 3.5 as it comes: vpMe() (range 4, sample step 10, likelihood threshold 1500, 5 x 5
// masks, 180 of them, mu1 = mu2 = 0.5), vpMbTracker's 30 iterations, faces appearing and
// disappearing at 89 deg, no scan-line visibility (back faces only). The same for both levels.
visp::VispMbSettings VispDefaults() {
  visp::VispMbSettings s;
  s.me_range = 4;
  s.me_sample_step = 10.0;
  s.me_threshold = 1500.0;
  s.me_mask_size = 5;
  s.me_mask_number = 180;
  s.me_mu1 = s.me_mu2 = 0.5;
  s.max_iterations = 30;
  s.angle_appear_deg = s.angle_disappear_deg = 89.0;
  s.scanline_visibility = false;
  return s;
}

// The tuned peer for one of C2's levels: seed 004 Table I's range, sample step and K, the
// faces' angles homing uses; ViSP's defaults for the rest (180 masks, mu1 = mu2 = 0.5)
// except the settings a user tunes first, chosen by a sweep on these frames
// (bench/README.md): the mask size (3 x 3: the mock-up's thin panels and small dishes;
// 5 x 5 doubles ViSP's error), the likelihood threshold and scan-line visibility.
visp::VispMbSettings VispTuned(const tracker::edge::EdgeTrackerParams& p, const EdgeBenchOptions& o) {
  visp::VispMbSettings s;
  s.me_range = p.search_range_px;
  s.me_sample_step = p.sample_step_px;
  s.me_threshold = o.peer_me_threshold;
  s.me_mask_size = o.peer_mask_size;
  s.max_iterations = p.max_iterations;
  s.angle_appear_deg = p.face_appear_deg;
  s.angle_disappear_deg = p.face_disappear_deg;
  s.scanline_visibility = o.peer_scanline;
  return s;
}

nlohmann::json SettingsJson(const visp::VispMbSettings& s) {
  return {{"me_range", s.me_range},
          {"me_sample_step", s.me_sample_step},
          {"me_threshold", s.me_threshold},
          {"me_mask_size", s.me_mask_size},
          {"me_mask_number", s.me_mask_number},
          {"me_mu1", s.me_mu1},
          {"me_mu2", s.me_mu2},
          {"max_iterations", s.max_iterations},
          {"angle_appear_deg", s.angle_appear_deg},
          {"angle_disappear_deg", s.angle_disappear_deg},
          {"scanline_visibility", s.scanline_visibility}};
}

struct Frames {
  std::vector<cv::Mat> images;  // 8-bit grey
  std::vector<core::SE3> truth;
};

// homing's tracker with the given modalities on every frame, from the true first pose;
// Track() timed alone (the same scope as the peer's). scene: the mesh for visibility by
// ray casts, or nullptr for the .cao's own faces' back-face tests (less than ViSP's
// scan-line visibility on the same faces: no occlusion).
std::expected<PoseScore, core::Error> TrackWithHoming(const scenarios::RendezvousWorld& world,
                                                      std::vector<tracker::ModelLevel> levels, const Frames& f,
                                                      std::vector<std::string> modalities,
                                                      const models::RayScene* scene, int& target_found) {
  tracker::ModelTrackerConfig tc;
  for (auto& l : levels) l.modalities = modalities;
  tc.levels = std::move(levels);
  auto ours = tracker::ModelTracker::Create(tc, world.tracker_camera(), scene);
  if (!ours) return std::unexpected(core::Error::BadInput(ours.error()));
  ours->Initialize(f.truth.front());
  PoseScore score;
  target_found = 0;
  for (std::size_t k = 0; k < f.images.size(); ++k) {
    const auto t0 = Clock::now();
    const auto r = ours->Track(f.images[k]);
    score.Add(std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), r.cMo, f.truth[k]);
    target_found += r.target_found;
  }
  return score;
}

// ViSP's vpMbGenericTracker on the same frames from the same pose, switching its model
// where homing's hysteresis does (far -> near below 0.41 m); peer_failures counts the
// frames where it threw and kept its last pose. settings: one per level.
std::expected<PoseScore, core::Error> TrackWithVisp(const scenarios::RendezvousWorld& world,
                                                    const std::vector<tracker::ModelLevel>& levels,
                                                    const std::vector<std::string>& cao, const Frames& f,
                                                    const std::vector<visp::VispMbSettings>& settings,
                                                    int& peer_failures) {
  const auto* pinhole = world.tracker_camera().As<core::PinholeCamera>();
  if (pinhole == nullptr || !pinhole->distortion.IsZero())
    return std::unexpected(
        core::Error::BadInput(std::string("the ViSP peer needs a pinhole camera without distortion")));
  const core::PinholeCamera& cam = *pinhole;
  const visp::VispPinhole vcam{cam.fx, cam.fy, cam.cx, cam.cy};
  visp::VispMbTracker visp;
  int level = 0;
  if (!visp.Configure(settings[0], vcam, cao[0]))
    return std::unexpected(core::Error::Internal("ViSP: " + visp.error()));
  const std::vector<cv::Mat>& frames = f.images;
  const std::vector<core::SE3>& truth = f.truth;
  const double switch_hysteresis_m = tracker::ModelTrackerConfig{}.switch_hysteresis_m;
  const cv::Mat& f0 = frames.front();
  if (!visp.Initialize(f0.data, f0.cols, f0.rows, static_cast<int>(f0.step), truth.front().Matrix())) {
    return std::unexpected(core::Error::Internal("ViSP: " + visp.error()));
  }
  PoseScore peer_score;
  peer_failures = 0;
  core::SE3 peer_pose = truth.front();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const cv::Mat& image = frames[k];
    const auto t0 = Clock::now();
    const double d = peer_pose.translation().norm();
    if (level == 0 && d < levels[0].min_distance_m - switch_hysteresis_m) {
      level = 1;
      if (!visp.Reload(image.data, image.cols, image.rows, static_cast<int>(image.step), settings[1], cao[1])) {
        return std::unexpected(core::Error::Internal("ViSP: " + visp.error()));
      }
    }
    if (visp.Track(image.data, image.cols, image.rows, static_cast<int>(image.step))) {
      const Eigen::Matrix4d M = visp.pose();
      peer_pose = core::SE3(M.topLeftCorner<3, 3>(), M.topRightCorner<3, 1>());
    } else {
      ++peer_failures;  // ViSP threw (e.g. no features left): the frame keeps the last pose
    }
    peer_score.Add(std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), peer_pose, truth[k]);
  }

  return peer_score;
}

// C2's bands (their distances and S, R, K) with the edges derived from the mock-up's mesh
// instead of the .cao (mesh_only.yaml's models), for the speed beside the .cao in
// the same process on the same frames.
std::expected<std::vector<tracker::ModelLevel>, core::Error> MeshOnlyLevels(
    const scenarios::RendezvousWorld& world, const std::vector<tracker::ModelLevel>& levels) {
  std::vector<scenarios::ModelBand> bands;
  for (const auto& l : levels) {
    scenarios::ModelBand b;
    b.name = l.name, b.min_distance_m = l.min_distance_m, b.max_distance_m = l.max_distance_m;
    b.sample_step_px = l.params.sample_step_px, b.search_range_px = l.params.search_range_px;
    b.max_iterations = l.params.max_iterations;
    bands.push_back(std::move(b));
  }
  return scenarios::ReadModelLevels(bands, {}, world.target().mesh.get(),
                                    scenarios::CentralFocalPx(world.tracker_camera()));
}

struct Runs {
  PoseScore ours, cao_only, hybrid, mesh_only, tuned, peer_default;
  int ours_found = 0, cao_only_found = 0, hybrid_found = 0, mesh_only_found = 0, tuned_failures = 0,
      default_failures = 0;
  std::vector<visp::VispMbSettings> tuned_settings;
};

// {speed, accuracy} of `ours` against `peer`: peer ms / ours ms, peer err_t / ours err_t.
nlohmann::json Ratios(const PoseScore& ours, const PoseScore& peer) {
  const double ms = PoseScore::Mean(ours.ms), t = PoseScore::Mean(ours.err_t_mm);
  return {{"speed", ms > 0 ? PoseScore::Mean(peer.ms) / ms : 0.0},
          {"accuracy", t > 0 ? PoseScore::Mean(peer.err_t_mm) / t : 0.0}};
}

nlohmann::json BenchJson(const Runs& r, const EdgeBenchOptions& o) {
  nlohmann::json j;
  j["stride"] = o.stride;
  j["scenario"] = "rendezvous/nominal (C2, 15 Hz)";
  j["ours"] = r.ours.Json();
  j["ours"]["target_found"] = r.ours_found;
  j["ours"]["modalities"] = "edge";
  j["ours"]["visibility"] = "ray casts on the mock-up's mesh";
  j["ours_cao_only"] = r.cao_only.Json();
  j["ours_cao_only"]["target_found"] = r.cao_only_found;
  j["ours_cao_only"]["visibility"] = "back-face tests on the .cao faces (no occlusion)";
  j["ours_mesh_only"] = r.mesh_only.Json();
  j["ours_mesh_only"]["target_found"] = r.mesh_only_found;
  j["ours_mesh_only"]["models"] = "C2's bands derived from the mesh (creases, boundaries, circles; no .cao)";
  j["ours_mesh_only"]["visibility"] = "ray casts on the mock-up's mesh";
  j["ours_edge_klt"] = r.hybrid.Json();
  j["ours_edge_klt"]["target_found"] = r.hybrid_found;
  j["ours_edge_klt"]["modalities"] = "edge+klt";
  j["peer_tuned"] = r.tuned.Json();
  j["peer_tuned"]["name"] = "ViSP 3.5 vpMbGenericTracker (EDGE_TRACKER), tuned";
  j["peer_tuned"]["exceptions"] = r.tuned_failures;
  j["peer_tuned"]["settings"] = {SettingsJson(r.tuned_settings[0]), SettingsJson(r.tuned_settings[1])};
  j["peer_default"] = r.peer_default.Json();
  j["peer_default"]["name"] = "ViSP 3.5 vpMbGenericTracker (EDGE_TRACKER), its defaults";
  j["peer_default"]["exceptions"] = r.default_failures;
  j["peer_default"]["settings"] = SettingsJson(VispDefaults());
  j["peer"] = j["peer_tuned"];  // the row the speed target is set against
  j["ratios"] = {{"ours_vs_peer_tuned", Ratios(r.ours, r.tuned)},
                 {"ours_vs_peer_default", Ratios(r.ours, r.peer_default)},
                 {"ours_cao_only_vs_peer_tuned", Ratios(r.cao_only, r.tuned)},
                 {"ours_cao_only_vs_peer_default", Ratios(r.cao_only, r.peer_default)}};
  j["speed_ratio"] = j["ratios"]["ours_vs_peer_tuned"]["speed"];
  j["accuracy_ratio"] = j["ratios"]["ours_vs_peer_tuned"]["accuracy"];
  const double ours_ms = PoseScore::Mean(r.ours.ms);
  j["edge_klt_cost_ratio"] = ours_ms > 0 ? PoseScore::Mean(r.hybrid.ms) / ours_ms : 0.0;
  j["mesh_only_cost_ratio"] = ours_ms > 0 ? PoseScore::Mean(r.mesh_only.ms) / ours_ms : 0.0;
  j["reproduce"] = fmt::format("homing bench edge --visp-threshold {} --visp-mask-size {} --visp-scanline {}{}",
                               o.peer_me_threshold, o.peer_mask_size, o.peer_scanline ? "true" : "false",
                               o.stride > 1 ? fmt::format(" --stride {}", o.stride) : std::string());
  j["note"] =
      "tracked: frames within 1 % of the distance and 2 deg of the truth; ms: Track() only, single thread; "
      "ratios: speed = peer ms / ours ms, accuracy = peer err_t / ours err_t (edges alone, as the peer); "
      "edge_klt_cost_ratio = hybrid ms / edge-only ms; mesh_only_cost_ratio = mesh-derived models' ms / .cao ms";
  return j;
}

// Every frame of the approach rendered once (8-bit grey), with its ground truth.
Frames RenderFrames(const scenarios::RendezvousWorld& world, const scenarios::ApproachPath& path,
                    const EdgeBenchOptions& o) {
  Frames rendered;
  sim::RenderOutput buffers;
  for (int k = 0;; k += o.stride) {
    const auto point = scenarios::ApproachPose(path, k / world.spec().rate_hz);
    if (!point || (o.max_frames > 0 && static_cast<int>(rendered.images.size()) >= o.max_frames)) break;
    world.Render(k, point->cMo, buffers);
    rendered.images.push_back(buffers.image.clone());
    rendered.truth.push_back(point->cMo);
  }
  return rendered;
}

}  // namespace

std::expected<std::string, core::Error> RunEdgeBench(const std::filesystem::path& out_dir, const EdgeBenchOptions& o) {
  if (o.stride < 1) return std::unexpected(core::Error::BadInput(std::string("stride must be >= 1")));
  // The fixture's defaults are nominal.yaml's world and approach.
  const scenarios::ApproachPath path;
  auto world = scenarios::RendezvousWorld::Create(scenarios::RendezvousWorldSpec{});
  if (!world) return std::unexpected(world.error());
  const auto& levels = world->target().Levels("C2");

  // The same models for both, as files for ViSP.
  std::error_code ec;
  std::filesystem::create_directories(out_dir / "models", ec);
  std::vector<std::string> cao;
  for (const auto& l : levels) {
    const auto path = out_dir / "models" / ("mockup_" + l.name + ".cao");
    if (auto ok = models::WriteCao(path, l.model); !ok) return std::unexpected(core::Error::Io(ok.error()));
    cao.push_back(path.string());
  }

  const Frames rendered = RenderFrames(*world, path, o);
  if (rendered.images.empty()) return std::unexpected(core::Error::BadInput(std::string("no frames")));

  // homing: edges alone with the mesh's visibility, with the .cao's alone (the information
  // ViSP has), then edges + KLT; ViSP tuned and at its own defaults.
  Runs runs;
  auto ours = TrackWithHoming(*world, levels, rendered, {"edge"}, &world->scene(), runs.ours_found);
  if (!ours) return std::unexpected(ours.error());
  auto cao_only = TrackWithHoming(*world, levels, rendered, {"edge"}, nullptr, runs.cao_only_found);
  if (!cao_only) return std::unexpected(cao_only.error());
  auto hybrid = TrackWithHoming(*world, levels, rendered, {"edge", "klt"}, &world->scene(), runs.hybrid_found);
  if (!hybrid) return std::unexpected(hybrid.error());
  auto mesh_levels = MeshOnlyLevels(*world, levels);
  if (!mesh_levels) return std::unexpected(mesh_levels.error());
  auto mesh_only =
      TrackWithHoming(*world, std::move(*mesh_levels), rendered, {"edge"}, &world->scene(), runs.mesh_only_found);
  if (!mesh_only) return std::unexpected(mesh_only.error());
  runs.tuned_settings = {VispTuned(levels[0].params, o), VispTuned(levels[1].params, o)};
  auto tuned = TrackWithVisp(*world, levels, cao, rendered, runs.tuned_settings, runs.tuned_failures);
  if (!tuned) return std::unexpected(tuned.error());
  auto peer_default =
      TrackWithVisp(*world, levels, cao, rendered, {VispDefaults(), VispDefaults()}, runs.default_failures);
  if (!peer_default) return std::unexpected(peer_default.error());
  runs.ours = std::move(*ours), runs.cao_only = std::move(*cao_only), runs.hybrid = std::move(*hybrid);
  runs.mesh_only = std::move(*mesh_only);
  runs.tuned = std::move(*tuned), runs.peer_default = std::move(*peer_default);
  nlohmann::json j = BenchJson(runs, o);
  j["frames"] = rendered.images.size();
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  return text;
}

}  // namespace homing::bench
