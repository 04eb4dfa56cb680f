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

std::expected<Traverse, core::Error> RenderTraverse(int width_px, const VoBenchOptions& o) {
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
  double x = -8.0, y = 0.05, heading = 0.0;
  for (int k = 0; k < o.stops; ++k) {
    if (k > 0) {  // commanded: step_m ahead, a small turn; truth: (1 - slip) of it, a heading error
      const double turn = (k % 3 == 0 ? 1.5 : -0.5) * kDeg, error = (k % 2 == 0 ? 0.4 : -0.3) * kDeg;
      const double moved = (1.0 - o.slip) * o.step_m;
      x += moved * std::cos(heading), y += moved * std::sin(heading), heading += turn + error;
      t.travelled_m += moved;
      const SE3 commanded(core::ExpSO3(Vec3(0, 0, turn)), Vec3(o.step_m, 0, 0));  // r0Mr1 by the wheels
      t.r1Mr0_predicted.push_back(commanded.Inverse());
    }
    t.sMr_true.push_back(world->SettledPose(x, y, heading));
    cv::Mat img[2];
    for (int side = 0; side < 2; ++side) {
      sensor.frame_index = 2 * k + side;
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

struct SideResult {
  std::vector<double> ms;
  int steps = 0, converged = 0;
  double drift_pct = 0.0, worst_step_mm = 0.0;
};

// Dead-reckons the side's motions from the first true pose and scores it.
void Score(const Traverse& t, const std::vector<SE3>& r1Mr0, SideResult& r) {
  SE3 sMr = t.sMr_true.front();
  for (std::size_t k = 0; k < r1Mr0.size(); ++k) {
    const SE3 truth = t.sMr_true[k + 1].Inverse() * t.sMr_true[k];
    r.worst_step_mm = std::max(r.worst_step_mm, 1e3 * (r1Mr0[k] * truth.Inverse()).translation().norm());
    sMr = sMr * r1Mr0[k].Inverse();
  }
  r.drift_pct = 100.0 * (sMr.translation() - t.sMr_true.back().translation()).norm() / t.travelled_m;
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

SideResult RunHoming(const Traverse& t) {
  const tracker::vo::VoParams params;
  auto frame = [&](std::size_t k) {
    return tracker::vo::StereoFrame{
        t.left[k], t.right[k], {core::Camera(t.cam), t.rMl.Inverse()}, {core::Camera(t.cam), t.rMr.Inverse()}};
  };
  SideResult r;
  std::vector<SE3> motions;
  auto t0 = std::chrono::steady_clock::now();
  tracker::vo::VoKeyframe key = tracker::vo::MakeKeyframe(frame(0), params);
  const double first_ms = MsSince(t0);  // the first update's scope: as the peer's, from detection on
  for (std::size_t k = 1; k < t.left.size(); ++k) {
    t0 = std::chrono::steady_clock::now();
    tracker::vo::VoUpdate u = tracker::vo::UpdateVisualOdometry(key, frame(k), t.r1Mr0_predicted[k - 1], params);
    r.ms.push_back(MsSince(t0) + (k == 1 ? first_ms : 0.0));
    ++r.steps, r.converged += u.converged;
    motions.push_back(u.r1Mr0);
    key = std::move(u.next);
  }
  Score(t, motions, r);
  return r;
}

// OpenCV's pipeline, one update: features in the old left image, their right matches by
// pyramidal LK (the pair is rectified: no distortion, parallel axes), triangulation, LK
// into the new left image from the predicted flow, PnP RANSAC. Motion in the left camera
// frame, carried to the rover frame through the same mounting.
std::optional<SE3> PeerUpdate(const Traverse& t, std::size_t k, const cv::Mat& K, const cv::Mat& P_l,
                              const cv::Mat& P_r) {
  std::vector<cv::Point2f> p_l, p_r, p_next;
  cv::goodFeaturesToTrack(t.left8[k - 1], p_l, 300, 0.01, 10.0);
  if (p_l.size() < 20) return std::nullopt;
  std::vector<uchar> ok_r, ok_n;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(t.left8[k - 1], t.right8[k - 1], p_l, p_r, ok_r, err);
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
  cv::calcOpticalFlowPyrLK(t.left8[k - 1], t.left8[k], from, p_next, ok_n, err, cv::Size(21, 21), 3,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (std::size_t i = 0; i < object.size(); ++i)
    if (ok_n[i]) obj.push_back(object[i]), img.push_back(p_next[i]);
  if (obj.size() < 20) return std::nullopt;
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, 100, 2.0, 0.99, inliers) ||
      inliers.size() < 20) {
    return std::nullopt;
  }
  Vec3 w, tr;
  for (int i = 0; i < 3; ++i) w[i] = rvec.at<double>(i), tr[i] = tvec.at<double>(i);
  const SE3 l1Ml0_peer(core::ExpSO3(w), tr);
  return t.rMl * l1Ml0_peer * lMr;
}

SideResult RunPeer(const Traverse& t) {
  const cv::Mat K = (cv::Mat_<double>(3, 3) << t.cam.fx, 0, t.cam.cx, 0, t.cam.fy, t.cam.cy, 0, 0, 1);
  const SE3 rMl_to_r = t.rMr.Inverse() * t.rMl;  // left camera frame to the right camera's
  cv::Mat Rt(3, 4, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt.at<double>(r, c) = rMl_to_r.rotation()(r, c);
    Rt.at<double>(r, 3) = rMl_to_r.translation()[r];
  }
  const cv::Mat P_l = K * cv::Mat::eye(3, 4, CV_64F), P_r = K * Rt;
  SideResult r;
  std::vector<SE3> motions;
  for (std::size_t k = 1; k < t.left.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto m = PeerUpdate(t, k, K, P_l, P_r);
    r.ms.push_back(MsSince(t0));
    ++r.steps, r.converged += m.has_value();
    motions.push_back(m ? *m : t.r1Mr0_predicted[k - 1]);
  }
  Score(t, motions, r);
  return r;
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
          {"drift_pct", r.drift_pct},
          {"worst_step_error_mm", r.worst_step_mm}};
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
      "made outside its timed scope; drift: final position error over the distance travelled";
  j["traverse"] = {{"stops", o.stops}, {"step_m", o.step_m}, {"slip", o.slip}};
  j["resolutions"] = nlohmann::json::array();
  for (int width : {640, 1024}) {
    auto t = RenderTraverse(width, o);
    if (!t) return std::unexpected(t.error());
    const SideResult ours = RunHoming(*t), peer = RunPeer(*t);
    nlohmann::json row{{"width_px", t->cam.width_px},
                       {"height_px", t->cam.height_px},
                       {"travelled_m", t->travelled_m},
                       {"homing", SideJson(ours)},
                       {"peer", SideJson(peer)}};
    row["speed_ratio"] = Median(peer.ms) / Median(ours.ms);
    row["drift_ratio"] = peer.drift_pct / std::max(ours.drift_pct, 1e-9);
    j["resolutions"].push_back(row);
  }
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error(), out_dir / "bench.json"));
  return text;
}

}  // namespace homing::bench
