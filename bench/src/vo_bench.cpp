#include "homing/bench/vo_bench.hpp"

#include "navcam_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <optional>
#include <random>
#include <vector>

#include "homing/core/atomic_file.hpp"
#include "homing/core/look_at.hpp"
#include "homing/core/so3.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/vo/visual_odometry.hpp"

namespace homing::bench {
namespace {

using core::SE3;
using core::Vec3;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The traverse: truth and wheel prediction per stop, and the rendered pairs.
struct Traverse {
  core::PinholeCamera cam;
  SE3 rMl, rMr;  // the mast pair in the rover frame (fixed pointing)
  std::vector<SE3> sMr_true, r1Mr0_predicted;
  std::vector<cv::Mat> left, right;  // CV_32F, [0, 1]
  std::vector<cv::Mat> left8, right8;
  double travelled_m = 0.0;
};

SE3 MastCamera(double y_m) {
  const Vec3 eye(0.3, y_m, 1.5), ahead(std::cos(25 * kDeg), 0.0, -std::sin(25 * kDeg));
  return core::LookAt(eye, eye + ahead, Vec3(0, 0, 1));
}

// Traverse `index`'s path: the first keeps the fixed pattern (a 1.5 deg turn every third stop,
// -0.5 deg otherwise, a heading error of +0.4 / -0.3 deg), the others start elsewhere on the
// incline and draw their turns (+-1.5 deg) and heading errors (0.2-0.5 deg, either sign) from
// their own seed, so that the drift is measured over several independent paths.
struct PathPlan {
  double x_m = -8.0, y_m = 0.05, heading_rad = 0.0;
  std::vector<double> turn_rad, error_rad;  // per step
};

PathPlan PlanPath(int index, int stops) {
  PathPlan plan;
  std::mt19937_64 rng(1000 + index);
  std::uniform_real_distribution<double> turn(-1.5, 1.5), error(0.2, 0.5), start(-1.0, 1.0);
  if (index > 0)
    plan.x_m = -8.0 + 0.5 * start(rng), plan.y_m = 1.5 * start(rng), plan.heading_rad = 10 * kDeg * start(rng);
  for (int k = 1; k < stops; ++k) {
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    const double turn_deg = index == 0 ? (k % 3 == 0 ? 1.5 : -0.5) : turn(rng);
    const double error_deg = index == 0 ? (k % 2 == 0 ? 0.4 : -0.3) : sign * error(rng);
    plan.turn_rad.push_back(turn_deg * kDeg), plan.error_rad.push_back(error_deg * kDeg);
  }
  return plan;
}

std::expected<Traverse, core::Error> RenderTraverse(int width_px, int index, const VoBenchOptions& o) {
  sim::RoverWorldParams wp;
  wp.terrain.size_m = 30.0, wp.terrain.type = models::TerrainType::kShallowIncline;
  wp.rocks.push_back({});
  wp.rocks.back().rock.radii_m = Vec3(0.45, 0.65, 0.42);
  auto world = sim::RoverWorld::Create(wp);
  if (!world) return std::unexpected(core::Error::Internal(world.error()));
  Traverse t;
  t.cam = NavcamBenchCamera();
  const double s = width_px / 1024.0;
  t.cam.width_px = width_px, t.cam.height_px = static_cast<int>(std::lround(768 * s));
  t.cam.fx *= s, t.cam.fy *= s, t.cam.cx = (t.cam.width_px - 1) / 2.0, t.cam.cy = (t.cam.height_px - 1) / 2.0;
  t.rMl = MastCamera(0.1), t.rMr = MastCamera(-0.1);
  const sim::Renderer renderer{core::Camera(t.cam)};
  sim::SensorModel sensor;
  const PathPlan plan = PlanPath(index, o.stops);
  double x = plan.x_m, y = plan.y_m, heading = plan.heading_rad;
  for (int k = 0; k < o.stops; ++k) {
    if (k > 0) {  // commanded: step_m ahead, a small turn; truth: (1 - slip) of it, a heading error
      const double turn = plan.turn_rad[k - 1], error = plan.error_rad[k - 1];
      const double moved = (1.0 - o.slip) * o.step_m;
      x += moved * std::cos(heading), y += moved * std::sin(heading), heading += turn + error;
      t.travelled_m += moved;
      const SE3 commanded(core::ExpSO3(Vec3(0, 0, turn)), Vec3(o.step_m, 0, 0));  // r0Mr1 by the wheels
      t.r1Mr0_predicted.push_back(commanded.Inverse());
    }
    t.sMr_true.push_back(world->SettledPose(x, y, heading));
    cv::Mat img[2];
    for (int side = 0; side < 2; ++side) {
      sensor.frame_index = 2 * (k + index * o.stops) + side;
      renderer.Render(world->scene(), t.sMr_true.back() * (side == 0 ? t.rMl : t.rMr), world->lighting(), sensor)
          .image.convertTo(img[side], CV_32F, 1.0 / 255.0);
    }
    t.left.push_back(img[0]), t.right.push_back(img[1]);
    cv::Mat l8, r8;
    img[0].convertTo(l8, CV_8U, 255.0), img[1].convertTo(r8, CV_8U, 255.0);
    t.left8.push_back(l8), t.right8.push_back(r8);
  }
  return t;
}

// One side over every traverse: update times, convergence, each traverse's drift and the
// step errors pooled.
struct SideResult {
  std::vector<double> ms, drift_pct;
  int steps = 0, converged = 0;
  double worst_step_mm = 0.0, step_mm_sum = 0.0;

  double MeanDriftPct() const {
    double sum = 0.0;
    for (double d : drift_pct) sum += d;
    return drift_pct.empty() ? 0.0 : sum / drift_pct.size();
  }
  double MaxDriftPct() const { return drift_pct.empty() ? 0.0 : *std::ranges::max_element(drift_pct); }
  double MeanStepMm() const { return steps == 0 ? 0.0 : step_mm_sum / steps; }
};

// Dead-reckons the side's motions on one traverse from its first true pose and adds its
// drift and step errors to r.
void Score(const Traverse& t, const std::vector<SE3>& r1Mr0, SideResult& r) {
  SE3 sMr = t.sMr_true.front();
  for (std::size_t k = 0; k < r1Mr0.size(); ++k) {
    const SE3 truth = t.sMr_true[k + 1].Inverse() * t.sMr_true[k];
    const double step_mm = 1e3 * (r1Mr0[k] * truth.Inverse()).translation().norm();
    r.worst_step_mm = std::max(r.worst_step_mm, step_mm), r.step_mm_sum += step_mm;
    sMr = sMr * r1Mr0[k].Inverse();
  }
  r.drift_pct.push_back(100.0 * (sMr.translation() - t.sMr_true.back().translation()).norm() / t.travelled_m);
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The least of `repeats` timings of f (each call gives the same result: the inputs are
// the same), so that the machine's noise falls out of both sides alike.
template <typename F>
double LeastMs(int repeats, F&& f) {
  double least = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    least = std::min(least, MsSince(t0));
  }
  return least;
}

// homing's VO, one update per stop from the last keyframe and the wheels' prediction.
struct HomingSide {
  const Traverse& t;
  tracker::vo::VoParams params;
  std::optional<tracker::vo::VoKeyframe> key;
  std::vector<SE3> motions;
  SideResult r;

  tracker::vo::StereoFrame Frame(std::size_t k) const {
    return {t.left[k], t.right[k], {core::Camera(t.cam), t.rMl.Inverse()}, {core::Camera(t.cam), t.rMr.Inverse()}};
  }
  void Step(std::size_t k, int repeats) {
    double first_ms = 0.0;  // the first update's scope, as the peer's: from detection on
    if (k == 1) first_ms = LeastMs(repeats, [&] { key = tracker::vo::MakeKeyframe(Frame(0), params); });
    tracker::vo::VoUpdate u;
    const double ms = LeastMs(
        repeats, [&] { u = tracker::vo::UpdateVisualOdometry(*key, Frame(k), t.r1Mr0_predicted[k - 1], params); });
    r.ms.push_back(ms + first_ms);
    ++r.steps, r.converged += u.converged;
    motions.push_back(u.r1Mr0);
    key = std::move(u.next);
  }
};

// The peer's knobs: OpenCV's own defaults where its API has them, the settings it is
// swept over otherwise.
struct PeerSettings {
  int corners = 300;  // goodFeaturesToTrack: maxCorners, qualityLevel, minDistance
  double quality = 0.01, min_distance_px = 10.0;
  int window_px = 21, levels = 3;  // calcOpticalFlowPyrLK (API defaults: 21x21, 3)
  double ransac_px = 2.0;          // solvePnPRansac (API defaults: 8 px, 100 iterations)
  int ransac_iterations = 100;

  nlohmann::json Json() const {
    return {{"corners", corners},
            {"quality", quality},
            {"min_distance_px", min_distance_px},
            {"window_px", window_px},
            {"levels", levels},
            {"ransac_px", ransac_px},
            {"ransac_iterations", ransac_iterations}};
  }
};

// The API's defaults, and for the corners (which have none) the OpenCV optical-flow
// tutorial's: 100 corners, quality 0.3, 7 px apart.
PeerSettings OpenCvDefaults() { return {100, 0.3, 7.0, 21, 3, 8.0, 100}; }

// The tuned peer is the least drift of this sweep (18 settings), at each size.
std::vector<PeerSettings> PeerSweep() {
  std::vector<PeerSettings> out;
  for (int corners : {150, 300, 600})
    for (int window : {15, 21})
      for (double ransac : {1.0, 2.0, 4.0}) out.push_back({corners, 0.01, 10.0, window, 3, ransac, 100});
  return out;
}

// OpenCV's pipeline, one update: features in the old left image, their right matches by
// pyramidal LK (the pair is rectified: no distortion, parallel axes), triangulation, LK
// into the new left image from the predicted flow, PnP RANSAC. Motion in the left camera
// frame, carried to the rover frame through the same mounting.
std::optional<SE3> PeerUpdate(const Traverse& t, std::size_t k, const cv::Mat& K, const cv::Mat& P_l,
                              const cv::Mat& P_r, const PeerSettings& o) {
  std::vector<cv::Point2f> p_l, p_r, p_next;
  cv::goodFeaturesToTrack(t.left8[k - 1], p_l, o.corners, o.quality, o.min_distance_px);
  if (p_l.size() < 20) return std::nullopt;
  std::vector<uchar> ok_r, ok_n;
  std::vector<float> err;
  const cv::Size window(o.window_px, o.window_px);
  const cv::TermCriteria lk_stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);  // the API's
  cv::calcOpticalFlowPyrLK(t.left8[k - 1], t.right8[k - 1], p_l, p_r, ok_r, err, window, o.levels, lk_stop);
  cv::Mat X;
  cv::triangulatePoints(P_l, P_r, p_l, p_r, X);
  // The predicted flow: each point moved by the wheels' motion, seen in the new left camera.
  const SE3 lMr = t.rMl.Inverse();
  const SE3 l1Ml0 = lMr * t.r1Mr0_predicted[k - 1] * t.rMl;
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> from;
  for (int i = 0; i < X.cols; ++i) {
    const float w = X.at<float>(3, i);
    if (!ok_r[i] || !(std::abs(w) > 1e-9f)) continue;
    const Vec3 p(X.at<float>(0, i) / w, X.at<float>(1, i) / w, X.at<float>(2, i) / w);
    if (!(p.z() > 0.3 && p.z() < 40.0)) continue;
    const Vec3 q = l1Ml0 * p;
    if (!(q.z() > 0.1)) continue;
    object.emplace_back(float(p.x()), float(p.y()), float(p.z()));
    from.push_back(p_l[i]);
    p_next.emplace_back(float(t.cam.fx * q.x() / q.z() + t.cam.cx), float(t.cam.fy * q.y() / q.z() + t.cam.cy));
  }
  if (object.size() < 20) return std::nullopt;
  cv::calcOpticalFlowPyrLK(t.left8[k - 1], t.left8[k], from, p_next, ok_n, err, window, o.levels, lk_stop,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (std::size_t i = 0; i < object.size(); ++i)
    if (ok_n[i]) obj.push_back(object[i]), img.push_back(p_next[i]);
  if (obj.size() < 20) return std::nullopt;
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, o.ransac_iterations, float(o.ransac_px), 0.99,
                          inliers) ||
      inliers.size() < 20) {
    return std::nullopt;
  }
  Vec3 w, tr;
  for (int i = 0; i < 3; ++i) w[i] = rvec.at<double>(i), tr[i] = tvec.at<double>(i);
  const SE3 l1Ml0_peer(core::ExpSO3(w), tr);
  return t.rMl * l1Ml0_peer * lMr;
}

// The projection matrices of a traverse's pair for triangulatePoints (left camera frame).
std::pair<cv::Mat, cv::Mat> StereoProjections(const Traverse& t, const cv::Mat& K) {
  const SE3 rMl_to_r = t.rMr.Inverse() * t.rMl;  // left camera frame to the right camera's
  cv::Mat Rt(3, 4, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt.at<double>(r, c) = rMl_to_r.rotation()(r, c);
    Rt.at<double>(r, 3) = rMl_to_r.translation()[r];
  }
  return {K * cv::Mat::eye(3, 4, CV_64F), K * Rt};
}

// homing and each of `peers` on one traverse, stop by stop (alternating, so that the
// machine's noise falls on all alike), each update timed as the least of `repeats` runs;
// added to ours and peer.
void RunSides(const Traverse& t, const std::vector<PeerSettings>& peers, int repeats, SideResult& ours_result,
              std::vector<SideResult>& peer) {
  const cv::Mat K = (cv::Mat_<double>(3, 3) << t.cam.fx, 0, t.cam.cx, 0, t.cam.fy, t.cam.cy, 0, 0, 1);
  const auto [P_l, P_r] = StereoProjections(t, K);
  HomingSide ours{t, {}, {}, {}, std::move(ours_result)};
  std::vector<std::vector<SE3>> peer_motions(peers.size());
  for (std::size_t k = 1; k < t.left.size(); ++k) {
    ours.Step(k, repeats);
    for (std::size_t s = 0; s < peers.size(); ++s) {
      std::optional<SE3> m;
      peer[s].ms.push_back(LeastMs(repeats, [&] { m = PeerUpdate(t, k, K, P_l, P_r, peers[s]); }));
      ++peer[s].steps, peer[s].converged += m.has_value();
      peer_motions[s].push_back(m ? *m : t.r1Mr0_predicted[k - 1]);
    }
  }
  Score(t, ours.motions, ours.r);
  for (std::size_t s = 0; s < peers.size(); ++s) Score(t, peer_motions[s], peer[s]);
  ours_result = std::move(ours.r);
}

// Both sides over every traverse.
std::pair<SideResult, std::vector<SideResult>> RunAll(const std::vector<Traverse>& traverses,
                                                      const std::vector<PeerSettings>& peers, int repeats) {
  SideResult ours;
  std::vector<SideResult> peer(peers.size());
  for (const Traverse& t : traverses) RunSides(t, peers, repeats, ours, peer);
  return {ours, peer};
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

nlohmann::json SideJson(const SideResult& r) {
  double mean = 0.0;
  for (double m : r.ms) mean += m / r.ms.size();
  return {{"ms_per_update_median", Median(r.ms)},
          {"ms_per_update_mean", mean},
          {"steps", r.steps},
          {"converged", r.converged},
          {"drift_pct", r.MeanDriftPct()},
          {"drift_pct_max", r.MaxDriftPct()},
          {"drift_pct_per_traverse", r.drift_pct},
          {"worst_step_error_mm", r.worst_step_mm},
          {"mean_step_error_mm", r.MeanStepMm()}};
}

// The sweep's best: the most converged steps, then the least mean drift over the traverses.
std::size_t BestOfSweep(const std::vector<SideResult>& swept) {
  std::size_t best = 0;
  for (std::size_t s = 1; s < swept.size(); ++s) {
    if (swept[s].converged > swept[best].converged ||
        (swept[s].converged == swept[best].converged && swept[s].MeanDriftPct() < swept[best].MeanDriftPct()))
      best = s;
  }
  return best;
}

// One image size: the sweep scored on drift once per setting, then homing, the defaults
// and the sweep's best timed together on the same traverses.
std::expected<nlohmann::json, core::Error> RunResolution(int width, const VoBenchOptions& o) {
  std::vector<Traverse> traverses;
  double travelled_m = 0.0;
  for (int i = 0; i < o.traverses; ++i) {
    auto t = RenderTraverse(width, i, o);
    if (!t) return std::unexpected(t.error());
    travelled_m += t->travelled_m;
    traverses.push_back(std::move(*t));
  }
  const std::vector<PeerSettings> sweep = PeerSweep();
  const auto swept = RunAll(traverses, sweep, 1).second;
  const std::size_t best = BestOfSweep(swept);
  nlohmann::json sweep_json = nlohmann::json::array();
  for (std::size_t s = 0; s < sweep.size(); ++s)
    sweep_json.push_back(
        {{"settings", sweep[s].Json()}, {"drift_pct", swept[s].MeanDriftPct()}, {"converged", swept[s].converged}});
  const PeerSettings defaults = OpenCvDefaults(), tuned = sweep[best];
  const auto [ours, peers] = RunAll(traverses, {defaults, tuned}, o.repeats);
  const Traverse& t0 = traverses.front();
  nlohmann::json row{{"width_px", t0.cam.width_px},      {"height_px", t0.cam.height_px},
                     {"traverses", o.traverses},         {"travelled_m", travelled_m},
                     {"homing", SideJson(ours)},         {"peer_default", SideJson(peers[0])},
                     {"peer_tuned", SideJson(peers[1])}, {"peer_sweep", sweep_json}};
  row["peer_default"]["settings"] = defaults.Json();
  row["peer_tuned"]["settings"] = tuned.Json();
  row["speed_ratio"] = Median(peers[1].ms) / Median(ours.ms);  // against the tuned peer
  row["speed_ratio_default"] = Median(peers[0].ms) / Median(ours.ms);
  row["drift_ratio"] = peers[1].MeanDriftPct() / std::max(ours.MeanDriftPct(), 1e-9);
  row["drift_ratio_default"] = peers[0].MeanDriftPct() / std::max(ours.MeanDriftPct(), 1e-9);
  row["step_error_ratio"] = peers[1].MeanStepMm() / std::max(ours.MeanStepMm(), 1e-9);
  return row;
}

}  // namespace

std::expected<std::string, core::Error> RunVoBench(const std::filesystem::path& out_dir, const VoBenchOptions& o) {
  cv::setNumThreads(1);  // one core for both sides
  nlohmann::json j;
  j["bench"] = "vo";
  j["peer"] =
      "OpenCV: goodFeaturesToTrack + calcOpticalFlowPyrLK (stereo and temporal) + triangulatePoints + "
      "solvePnPRansac";
  j["note"] =
      "same pairs, calibration (pinhole, no distortion) and wheel prediction; the peer gets 8-bit copies "
      "made outside its timed scope; the sides alternate stop by stop and each update's time is the least of "
      "`repeats` runs of it (the same inputs, the same result); drift: final position error over the distance "
      "travelled, per traverse, and its mean over the traverses; peer_default: the API's defaults (corners: the OpenCV "
      "optical-flow tutorial's), peer_tuned: "
      "the sweep's least mean drift among its most converged settings, tuned on the same traverses it is "
      "scored on; ratios: peer / homing";
  j["traverse"] = {{"traverses", o.traverses}, {"stops", o.stops}, {"step_m", o.step_m}, {"slip", o.slip}};
  j["repeats"] = o.repeats;
  j["resolutions"] = nlohmann::json::array();
  for (int width : {640, 1024}) {
    auto row = RunResolution(width, o);
    if (!row) return std::unexpected(row.error());
    j["resolutions"].push_back(std::move(*row));
  }
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error(), out_dir / "bench.json"));
  return text;
}

}  // namespace homing::bench
