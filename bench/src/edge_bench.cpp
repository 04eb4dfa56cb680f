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

struct Frames {
  std::vector<cv::Mat> images;  // 8-bit grey
  std::vector<core::SE3> truth;
};

// homing's tracker with the given modalities on every frame, from the true first pose;
// Track() timed alone (the same scope as the peer's).
std::expected<Score, core::Error> TrackWithHoming(const scenarios::OpenLoopWorld& world,
                                                  std::vector<tracker::edge::ModelLevel> levels, const Frames& f,
                                                  tracker::edge::ModalitySet modalities, int& target_found) {
  tracker::edge::EdgeTrackerConfig tc;
  for (auto& l : levels) l.modalities = modalities;
  tc.levels = std::move(levels);
  auto ours = tracker::edge::EdgeTracker::Create(tc, world.tracker_camera(), &world.scene());
  if (!ours) return std::unexpected(core::Error::BadInput(ours.error()));
  ours->Initialize(f.truth.front());
  Score score;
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
// frames where it threw and kept its last pose.
std::expected<Score, core::Error> TrackWithVisp(const scenarios::OpenLoopWorld& world,
                                                const std::vector<tracker::edge::ModelLevel>& levels,
                                                const std::vector<std::string>& cao, const Frames& f,
                                                double me_threshold, int& peer_failures) {
  const auto* pinhole = world.tracker_camera().As<core::PinholeCamera>();
  if (pinhole == nullptr || !pinhole->distortion.IsZero())
    return std::unexpected(
        core::Error::BadInput(std::string("the ViSP peer needs a pinhole camera without distortion")));
  const core::PinholeCamera& cam = *pinhole;
  const visp::VispPinhole vcam{cam.fx, cam.fy, cam.cx, cam.cy};
  visp::VispMbTracker visp;
  int level = 0;
  if (!visp.Configure(VispLevel(levels[0].params, me_threshold), vcam, cao[0]))
    return std::unexpected(core::Error::Internal("ViSP: " + visp.error()));
  const std::vector<cv::Mat>& frames = f.images;
  const std::vector<core::SE3>& truth = f.truth;
  const double switch_hysteresis_m = tracker::edge::EdgeTrackerConfig{}.switch_hysteresis_m;
  const cv::Mat& f0 = frames.front();
  if (!visp.Initialize(f0.data, f0.cols, f0.rows, static_cast<int>(f0.step), truth.front().Matrix())) {
    return std::unexpected(core::Error::Internal("ViSP: " + visp.error()));
  }
  Score peer_score;
  peer_failures = 0;
  core::SE3 peer_pose = truth.front();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const cv::Mat& image = frames[k];
    const auto t0 = Clock::now();
    const double d = peer_pose.translation().norm();
    if (level == 0 && d < levels[0].min_distance_m - switch_hysteresis_m) {
      level = 1;
      if (!visp.Reload(image.data, image.cols, image.rows, static_cast<int>(image.step),
                       VispLevel(levels[1].params, me_threshold), cao[1])) {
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

}  // namespace

std::expected<std::string, core::Error> RunEdgeBench(const std::filesystem::path& out_dir, const EdgeBenchOptions& o) {
  if (o.stride < 1) return std::unexpected(core::Error::BadInput(std::string("stride must be >= 1")));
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
    if (auto ok = models::WriteCao(path, l.model); !ok) return std::unexpected(core::Error::Io(ok.error()));
    cao.push_back(path.string());
  }

  // Render every frame once (8-bit grey), with its ground truth.
  Frames rendered;
  std::vector<cv::Mat>& frames = rendered.images;
  std::vector<core::SE3>& truth = rendered.truth;
  sim::RenderOutput buffers;
  for (int k = 0;; k += o.stride) {
    const auto point = scenarios::OpenLoopTrajectory(config, k / config.rate_hz);
    if (!point || (o.max_frames > 0 && static_cast<int>(frames.size()) >= o.max_frames)) break;
    world->Render(k, point->cMo, buffers);
    frames.push_back(buffers.image.clone());
    truth.push_back(point->cMo);
  }
  if (frames.empty()) return std::unexpected(core::Error::BadInput(std::string("no frames")));

  // homing: edges alone (the configuration compared with the peer), then edges + KLT.
  int ours_flagged = 0, hybrid_flagged = 0;
  const auto ours_score = TrackWithHoming(*world, levels, rendered, {true, false}, ours_flagged);
  if (!ours_score) return std::unexpected(ours_score.error());
  const auto hybrid_score = TrackWithHoming(*world, levels, rendered, {true, true}, hybrid_flagged);
  if (!hybrid_score) return std::unexpected(hybrid_score.error());
  int peer_failures = 0;
  const auto peer = TrackWithVisp(*world, levels, cao, rendered, o.peer_me_threshold, peer_failures);
  if (!peer) return std::unexpected(peer.error());
  const Score& peer_score = *peer;

  nlohmann::json j;
  j["frames"] = frames.size();
  j["stride"] = o.stride;
  j["scenario"] = "rendezvous/nominal (C2, 15 Hz)";
  j["ours"] = ours_score->Json();
  j["ours"]["target_found"] = ours_flagged;
  j["ours"]["modalities"] = "edge";
  j["ours_edge_klt"] = hybrid_score->Json();
  j["ours_edge_klt"]["target_found"] = hybrid_flagged;
  j["ours_edge_klt"]["modalities"] = "edge+klt";
  j["peer"] = peer_score.Json();
  j["peer"]["name"] = "ViSP 3.5 vpMbGenericTracker (EDGE_TRACKER, scan-line visibility)";
  j["peer"]["exceptions"] = peer_failures;
  j["peer"]["me_threshold"] = o.peer_me_threshold;
  const double ours_ms = Score::Mean(ours_score->ms), peer_ms = Score::Mean(peer_score.ms);
  j["edge_klt_cost_ratio"] = ours_ms > 0 ? Score::Mean(hybrid_score->ms) / ours_ms : 0.0;
  j["speed_ratio"] = ours_ms > 0 ? peer_ms / ours_ms : 0.0;
  const double ours_t = Score::Mean(ours_score->err_t_mm), peer_t = Score::Mean(peer_score.err_t_mm);
  j["accuracy_ratio"] = ours_t > 0 ? peer_t / ours_t : 0.0;
  j["note"] =
      "tracked: frames within 1 % of the distance and 2 deg of the truth; ms: Track() only, single thread; "
      "accuracy_ratio = peer err_t / ours err_t (edges alone, as the peer); edge_klt_cost_ratio = hybrid ms / "
      "edge-only ms";
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  return text;
}

}  // namespace homing::bench
