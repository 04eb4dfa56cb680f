#include "homing/scenarios/vo_images.hpp"

#include <fmt/format.h>
#include <sstream>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "homing/core/atomic_file.hpp"
#include "homing/core/types.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/tracking_loop.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;

// One time per pair from the file, or the pair index.
std::expected<std::vector<double>, core::Error> ReadTimes(const std::filesystem::path& path, std::size_t pairs) {
  std::vector<double> t;
  if (path.empty()) {
    for (std::size_t k = 0; k < pairs; ++k) t.push_back(static_cast<double>(k));
    return t;
  }
  auto text = core::ReadTextFile(path);
  if (!text) return std::unexpected(core::Error::BadInput(text.error()));
  std::istringstream in(*text);
  std::string line;
  for (int n = 1; std::getline(in, line) && t.size() <= pairs; ++n) {
    if (line.empty() || line[0] == '#') continue;
    char* end = nullptr;
    const double v = std::strtod(line.c_str(), &end);
    if (end == line.c_str() || !std::isfinite(v) || (!t.empty() && !(v > t.back())))
      return std::unexpected(core::Error::BadInput(
          fmt::format("{}:{}: timestamps: one increasing finite time (s) per line", path.string(), n)));
    t.push_back(v);
  }
  if (t.size() != pairs)
    return std::unexpected(core::Error::BadInput(
        fmt::format("{}: timestamps: {} times for {} pairs (one per pair)", path.string(), t.size(), pairs)));
  return t;
}

tracker::vo::StereoFrame Frame(const StereoSequence& s, std::pair<cv::Mat, cv::Mat> images) {
  return {std::move(images.first), std::move(images.second), s.left_r, s.right_r};
}

std::string TumLine(double t, const SE3& sMr) {
  const Eigen::Quaterniond q(sMr.rotation());
  const core::Vec3& p = sMr.translation();
  return fmt::format("{:.6f} {:.6f} {:.6f} {:.6f} {:.9f} {:.9f} {:.9f} {:.9f}\n", t, p.x(), p.y(), p.z(), q.x(), q.y(),
                     q.z(), q.w());
}

}  // namespace

namespace {

// VO's state between pairs: the last keyframe, updated from every pair.
struct VoTracker {
  tracker::vo::VoKeyframe keyframe;
  const tracker::vo::VoParams& params;
};

// The user's pairs as a kind of the one frame loop: frame k is pair k + 1 (pair 0 is the
// first keyframe); Track runs VO from the odometry's prediction; Act keeps the step and
// the next keyframe.
class VoImagesKind {
 public:
  VoImagesKind(const StereoSequence& s, const std::vector<double>& times, VoImagesRun& run)
      : s_(s), times_(times), run_(run) {}

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, const VoTracker&) {
    const std::size_t pair = static_cast<std::size_t>(k) + 1;
    if (pair >= s_.left.size()) return std::nullopt;
    auto images = ReadStereoPair(s_, pair);
    if (!images) return std::unexpected(images.error());
    frame_ = Frame(s_, std::move(*images));
    AcquiredFrame f;
    f.image = frame_.left;
    f.t_s = times_[pair];
    f.source_index = static_cast<int>(pair);
    return f;
  }
  tracker::vo::VoUpdate Track(VoTracker& t, const AcquiredFrame& f) {
    const std::size_t k = static_cast<std::size_t>(f.source_index);
    const SE3 r1Mr0_predicted = s_.sMr[k].Inverse() * s_.sMr[k - 1];
    return tracker::vo::UpdateVisualOdometry(t.keyframe, frame_, r1Mr0_predicted, t.params);
  }
  std::expected<bool, core::Error> Act(int, VoTracker& t, const tracker::vo::VoUpdate& u, const FrameRecord& record) {
    VoImagesStep step;
    step.ms = record.track_ms;
    step.pair = record.index, step.left_file = s_.left[record.index], step.t_s = record.t_s;
    step.sMr = run_.steps.back().sMr * u.r1Mr0.Inverse();
    step.sMr_odometry = s_.sMr[record.index];
    t.keyframe = u.next;
    step.update = u;
    step.update.next = {};
    run_.steps.push_back(std::move(step));
    return true;
  }

 private:
  const StereoSequence& s_;
  const std::vector<double>& times_;
  VoImagesRun& run_;
  tracker::vo::StereoFrame frame_;
};

}  // namespace

std::expected<VoImagesRun, core::Error> RunVoImages(const VoImagesConfig& config) {
  VoImagesRun run;
  run.config = config;
  if (auto ok = config.vo.Validate(); !ok)
    return std::unexpected(core::Error::BadInput(core::Within("vo", ok.error())));
  auto sequence = OpenedStereoSequence(config);
  if (!sequence) return std::unexpected(sequence.error());
  const StereoSequence& s = *sequence;
  auto times = ReadTimes(config.timestamps, s.left.size());
  if (!times) return std::unexpected(times.error());
  run.pairs = static_cast<int>(s.left.size()), run.odometry = s.odometry;
  auto first = ReadStereoPair(s, 0);
  if (!first) return std::unexpected(first.error());
  VoTracker vo{tracker::vo::MakeKeyframe(Frame(s, std::move(*first)), config.vo), config.vo};
  run.steps.push_back({0, s.left[0], (*times)[0], SE3(), SE3(), {}, 0.0});
  ExpectFrames(static_cast<std::int64_t>(s.left.size()) - 1);
  VoImagesKind kind(s, *times, run);
  auto frames = RunTrackingLoop(kind, vo);
  if (!frames) return std::unexpected(frames.error());
  return run;
}

std::string VoImagesSummaryJson(const VoImagesRun& run) {
  nlohmann::json j;
  j["kind"] = "vo_images";
  j["name"] = run.config.name;
  j["pairs"] = run.pairs;
  j["odometry"] = run.odometry;
  int converged = 0;
  double length = 0.0, ms_max = 0.0, ms_sum = 0.0;
  nlohmann::json failures = nlohmann::json::array();
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    const VoImagesStep& s = run.steps[k];
    converged += s.update.converged;
    if (!s.update.converged)
      failures.push_back(fmt::format("pair {}: {}", s.pair, tracker::vo::ToString(s.update.failure)));
    length += (s.sMr.translation() - run.steps[k - 1].sMr.translation()).norm();
    ms_sum += s.ms, ms_max = std::max(ms_max, s.ms);
  }
  const int steps = std::max(1, run.pairs - 1);
  j["vo"] = {{"steps", run.pairs - 1},
             {"converged", converged},
             {"converged_pct", 100.0 * converged / steps},
             {"failures", failures},
             {"path_length_m", length},
             {"ms_per_step", {{"mean", ms_sum / steps}, {"max", ms_max}}}};
  const SE3& last = run.steps.back().sMr;
  j["final_pose"] = {{"x_m", last.translation().x()}, {"y_m", last.translation().y()}, {"z_m", last.translation().z()}};
  if (run.odometry) {
    const core::Vec3 d = last.translation() - run.steps.back().sMr_odometry.translation();
    j["odometry_difference_m"] = d.norm();  // what VO corrected: slip the wheels did not see
  }
  j["frame_note"] = "poses of the rover at each pair in the first pair's rover frame (x forward, y left, z up)";
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteVoImagesOutputs(const VoImagesRun& run, const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "summary.json", VoImagesSummaryJson(run)); !ok) return ok;
  std::string csv =
      "pair,file,t_s,x_m,y_m,z_m,qx,qy,qz,qw,converged,failure,keyframe_points,tracked,matched,inliers,"
      "residual_rms_px,sigma_vx_m,sigma_vy_m,sigma_vz_m,ms\n";
  std::string tum = "# timestamp tx ty tz qx qy qz qw (homing vo_images: the rover in the first pair's frame)\n";
  std::string odometry = "# timestamp tx ty tz qx qy qz qw (the odometry file's poses)\n";
  for (const VoImagesStep& s : run.steps) {
    const Eigen::Quaterniond q(s.sMr.rotation());
    const core::Vec3& p = s.sMr.translation();
    const auto& u = s.update;
    csv += fmt::format(
        "{},\"{}\",{:.6f},{:.6f},{:.6f},{:.6f},{:.9f},{:.9f},{:.9f},{:.9f},{},{},{},{},{},{},{:.3f},{:.3e},{:.3e},"
        "{:.3e},{:.2f}\n",
        s.pair, s.left_file.filename().string(), s.t_s, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w(),
        s.pair == 0 || u.converged ? 1 : 0, s.pair == 0 ? "" : tracker::vo::ToString(u.failure), u.keyframe_points,
        u.tracked, u.matched, u.inliers, u.residual_rms_px, std::sqrt(u.covariance(0, 0)),
        std::sqrt(u.covariance(1, 1)), std::sqrt(u.covariance(2, 2)), s.ms);
    tum += TumLine(s.t_s, s.sMr);
    odometry += TumLine(s.t_s, s.sMr_odometry);
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "trajectory.csv", csv); !ok) return ok;
  if (auto ok = core::WriteFileAtomically(out_dir / "trajectory.tum", tum); !ok) return ok;
  if (run.odometry) return core::WriteFileAtomically(out_dir / "odometry.tum", odometry);
  return {};
}

}  // namespace homing::scenarios
