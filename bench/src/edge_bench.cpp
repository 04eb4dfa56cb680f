#include "homing/bench/edge_bench.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "homing/core/atomic_file.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/scenarios/open_loop.hpp"
#include "homing/tracker/edge/edge_tracker.hpp"
#include "homing/visp/mb_tracker.hpp"

namespace homing::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Score {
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
  nlohmann::json Json() const {
    return {{"ms_per_frame", Mean(ms)},
            {"err_t_mm_mean", Mean(err_t_mm)},
            {"err_r_deg_mean", Mean(err_r_deg)},
            {"tracked", tracked}};
  }
};

// ViSP's vpMe for one of C2's levels: seed 004 Table I's range, sample step and K; its
// documented defaults for the rest (180 masks, mu1 = mu2 = 0.5), except the two a user
// tunes first, chosen by a sweep on these frames (bench/README.md): 3 x 3 masks (the
// mock-up's thin panels and small dishes; 5 x 5 doubles ViSP's error) and the likelihood
// threshold.
visp::VispMbSettings VispLevel(const tracker::edge::EdgeTrackerParams& p, double threshold) {
  visp::VispMbSettings s;
  s.me_range = p.search_range_px;
  s.me_sample_step = p.sample_step_px;
  s.me_threshold = threshold;
  s.me_mask_size = 3;
  s.max_iterations = p.max_iterations;
  s.angle_appear_deg = p.face_appear_deg;
  s.angle_disappear_deg = p.face_disappear_deg;
  s.scanline_visibility = true;
  return s;
}

}  // namespace

std::expected<std::string, std::string> RunEdgeBench(const std::filesystem::path& out_dir, const EdgeBenchOptions& o) {
  if (o.stride < 1) return std::unexpected(std::string("stride must be >= 1"));
  scenarios::OpenLoopConfig config;  // the built-in values are nominal.yaml's
  config.configuration = "C2";
  auto world = scenarios::OpenLoopWorld::Create(config);
  if (!world) return std::unexpected(world.error());
  const auto& p = world->params();
  const auto levels = tracker::edge::PresetC2(models::BuildSatelliteFarModel(p), models::BuildSatelliteNearModel(p));

  // The same models for both, as files for ViSP.
  std::error_code ec;
  std::filesystem::create_directories(out_dir / "models", ec);
  std::vector<std::string> cao;
  for (const auto& l : levels) {
    const auto path = out_dir / "models" / ("mockup_" + l.name + ".cao");
    if (auto ok = models::WriteCao(path, l.model); !ok) return std::unexpected(ok.error());
    cao.push_back(path.string());
  }

  // Render every frame once (8-bit grey), with its ground truth.
  std::vector<cv::Mat> frames;
  std::vector<core::SE3> truth;
  sim::RenderOutput buffers;
  for (int k = 0;; k += o.stride) {
    const auto point = scenarios::OpenLoopTrajectory(config, k / config.rate_hz);
    if (!point || (o.max_frames > 0 && static_cast<int>(frames.size()) >= o.max_frames)) break;
    world->Render(k, point->cMo, buffers);
    frames.push_back(buffers.image.clone());
    truth.push_back(point->cMo);
  }
  if (frames.empty()) return std::unexpected(std::string("no frames"));

  // homing.
  tracker::edge::EdgeTrackerConfig tc;
  tc.levels = levels;
  auto ours = tracker::edge::EdgeTracker::Create(tc, world->camera(), &world->scene());
  if (!ours) return std::unexpected(ours.error());
  ours->Initialize(truth.front());
  Score ours_score;
  int ours_flagged = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto t0 = Clock::now();
    const auto r = ours->Track(frames[k]);
    ours_score.Add(std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), r.cMo, truth[k]);
    ours_flagged += r.target_found;
  }

  // ViSP, switching its model where homing's hysteresis does (far -> near below 0.41 m).
  const auto* pinhole = world->camera().As<core::PinholeCamera>();
  if (pinhole == nullptr || !pinhole->distortion.IsZero())
    return std::unexpected(std::string("the ViSP peer needs a pinhole camera without distortion"));
  const core::PinholeCamera& cam = *pinhole;
  const visp::VispPinhole vcam{cam.fx, cam.fy, cam.cx, cam.cy};
  visp::VispMbTracker visp;
  int level = 0;
  if (!visp.Configure(VispLevel(levels[0].params, o.peer_me_threshold), vcam, cao[0]))
    return std::unexpected("ViSP: " + visp.error());
  const cv::Mat& f0 = frames.front();
  if (!visp.Initialize(f0.data, f0.cols, f0.rows, static_cast<int>(f0.step), truth.front().Matrix())) {
    return std::unexpected("ViSP: " + visp.error());
  }
  Score peer_score;
  int peer_failures = 0;
  core::SE3 peer_pose = truth.front();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const cv::Mat& f = frames[k];
    const auto t0 = Clock::now();
    const double d = peer_pose.translation().norm();
    if (level == 0 && d < levels[0].min_distance_m - tc.switch_hysteresis_m) {
      level = 1;
      if (!visp.Reload(f.data, f.cols, f.rows, static_cast<int>(f.step),
                       VispLevel(levels[1].params, o.peer_me_threshold), cao[1])) {
        return std::unexpected("ViSP: " + visp.error());
      }
    }
    if (visp.Track(f.data, f.cols, f.rows, static_cast<int>(f.step))) {
      const Eigen::Matrix4d M = visp.pose();
      peer_pose = core::SE3(M.topLeftCorner<3, 3>(), M.topRightCorner<3, 1>());
    } else {
      ++peer_failures;  // ViSP threw (e.g. no features left): the frame keeps the last pose
    }
    peer_score.Add(std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), peer_pose, truth[k]);
  }

  nlohmann::json j;
  j["frames"] = frames.size();
  j["stride"] = o.stride;
  j["scenario"] = "rendezvous/nominal (C2, 15 Hz)";
  j["ours"] = ours_score.Json();
  j["ours"]["target_found"] = ours_flagged;
  j["peer"] = peer_score.Json();
  j["peer"]["name"] = "ViSP 3.5 vpMbGenericTracker (EDGE_TRACKER, scan-line visibility)";
  j["peer"]["exceptions"] = peer_failures;
  j["peer"]["me_threshold"] = o.peer_me_threshold;
  const double ours_ms = Score::Mean(ours_score.ms), peer_ms = Score::Mean(peer_score.ms);
  j["speed_ratio"] = ours_ms > 0 ? peer_ms / ours_ms : 0.0;
  const double ours_t = Score::Mean(ours_score.err_t_mm), peer_t = Score::Mean(peer_score.err_t_mm);
  j["accuracy_ratio"] = ours_t > 0 ? peer_t / ours_t : 0.0;
  j["note"] =
      "tracked: frames within 1 % of the distance and 2 deg of the truth; ms: Track() only, single thread; "
      "accuracy_ratio = peer err_t / ours err_t";
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok) return std::unexpected(ok.error());
  return text;
}

}  // namespace homing::bench
