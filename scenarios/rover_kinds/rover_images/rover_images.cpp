#include "homing/scenarios/rover_images.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_conversion.hpp"
#include "homing/core/camera_io.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/stereo_extrinsics.hpp"
#include "homing/core/types.hpp"
#include "homing/scenarios/rover_products.hpp"
#include "homing/scenarios/run_summary.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec3;
using tracker::target::VisualTargetTracker;
using tracker::target::VisualTargetUpdate;

std::expected<tracker::target::StereoStop, core::Error> ReadStop(const StereoSequence& s, std::size_t k) {
  auto pair = ReadStereoPair(s, k);
  if (!pair) return std::unexpected(pair.error());
  const SE3 rMs = s.sMr[k].Inverse();  // the cameras take site-frame points
  return tracker::target::StereoStop{pair->first, pair->second, s.left_r.InFrame(rMs), s.right_r.InFrame(rMs)};
}

// The pairs after the first through one configuration, as a kind of the one frame loop.
struct ImagesKind {
  const StereoSequence& pairs;
  bool odometry;
  double max_step_m;
  RoverImagesTrack& track;
  tracker::target::StereoStop stop;
  std::vector<cv::Mat> subframes;

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, VisualTargetTracker& t) {
    const std::size_t pair = static_cast<std::size_t>(k) + 1;
    if (pair >= pairs.left.size()) return std::nullopt;
    auto s = ReadStop(pairs, pair);
    if (!s) return std::unexpected(s.error());
    stop = std::move(*s);
    t.Drove(odometry ? (pairs.sMr[pair].translation() - pairs.sMr[pair - 1].translation()).norm() : max_step_m);
    AcquiredFrame f;
    f.image = stop.left;
    f.t_s = static_cast<double>(pair);
    f.source_index = static_cast<int>(pair);
    return f;
  }
  VisualTargetUpdate Track(VisualTargetTracker& t, const AcquiredFrame&) { return t.Update(stop); }
  std::expected<bool, core::Error> Act(int k, VisualTargetTracker&, const VisualTargetUpdate& u,
                                       const FrameRecord& record) {
    track.steps.push_back({k + 1, pairs.left[static_cast<std::size_t>(k) + 1], record, u});
    ++track.updates;
    track.found += u.target_found ? 1 : 0;
    subframes.push_back(Subframe(stop.left, u.left_px));
    track.final_left = stop.left;
    return u.status.state != core::TrackerState::kFailed;
  }
};

std::expected<RoverImagesTrack, core::Error> TrackPairs(const StereoSequence& pairs,
                                                        const tracker::target::StereoStop& first,
                                                        const RoverImagesConfig& c, const RoverTrackerConfig& cfg) {
  RoverImagesTrack track;
  track.tracker = cfg.name;
  track.final_left = first.left;
  tracker::target::VisualTargetTrackerParams params = cfg.params;
  if (c.scale_to_focal) params = tracker::target::ScaledToFocal(params, first.left_s.model.FocalPx());
  params.designation_min_range_m = c.min_range_m, params.designation_max_range_m = c.max_range_m;
  if (c.odometry.empty()) params.point.slip_mean = 1.0, params.point.slip_sigma = 0.0;
  auto t = VisualTargetTracker::Designate(first, c.designated_px, params);
  if (!t) {
    track.designation_error = t.error(), track.final_state = core::TrackerState::kFailed;
    return track;
  }
  track.designated_p_s = t->target_s();
  ImagesKind kind{pairs, !c.odometry.empty(), c.max_step_m, track, {}, {}};
  auto frames = RunTrackingLoop(kind, *t);
  if (!frames) return std::unexpected(frames.error());
  track.final_state = t->status().state;
  track.subframe_strip = SubframeStrip(kind.subframes, params.template_px);
  return track;
}

}  // namespace

std::expected<void, core::InputError> RoverImagesConfig::Validate() const {
  if (left.empty() || right.empty()) return std::unexpected(core::FieldError("left", "and right: required"));
  if (left_camera.empty() || right_camera.empty())
    return std::unexpected(core::FieldError("calibration.left", "and calibration.right: required"));
  if (max_pairs < 2)
    return std::unexpected(core::FieldError("max_pairs", fmt::format("must be >= 2 (got {})", max_pairs)));
  if (!(max_step_m > 0.0 && max_step_m <= 100.0))
    return std::unexpected(core::FieldError("max_step_m", fmt::format("must be in (0, 100] (got {})", max_step_m)));
  if (!(std::abs(right_R.determinant() - 1.0) < 1e-6 && (right_R * right_R.transpose()).isIdentity(1e-6)))
    return std::unexpected(core::FieldError("calibration.R", "must be a rotation matrix"));
  if (auto ok = core::CheckStereoExtrinsics({right_R, right_T_m}); !ok && extrinsics.empty())
    return std::unexpected(core::FieldError("calibration.T", ok.error()));
  for (const auto& t : trackers)
    if (auto ok = t.params.Validate(); !ok)
      return std::unexpected(core::Within(fmt::format("trackers.{}", t.name), ok.error()));
  return {};
}

std::expected<RoverImagesRun, core::Error> RunRoverImages(const RoverImagesConfig& config) {
  RoverImagesRun run;
  run.config = config;
  if (run.config.trackers.empty()) run.config.trackers = {FlownTracker()};
  const RoverImagesConfig& c = run.config;
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  auto sequence = OpenedStereoSequence(c);
  if (!sequence) return std::unexpected(sequence.error());
  const StereoSequence& pairs = *sequence;
  run.pairs = static_cast<int>(pairs.left.size()), run.odometry = !c.odometry.empty();
  auto first = ReadStop(pairs, 0);
  if (!first) return std::unexpected(first.error());
  const auto px = c.designated_px;
  if (!(px.x() >= 0 && px.y() >= 0 && px.x() <= first->left.cols - 1 && px.y() <= first->left.rows - 1)) {
    return std::unexpected(core::Error::BadInput(fmt::format("designation.pixel ({}, {}) is outside the {}x{} image",
                                                             px.x(), px.y(), first->left.cols, first->left.rows)));
  }
  run.first_left = first->left;
  for (const auto& t : c.trackers) {
    auto track = TrackPairs(pairs, *first, c, t);
    if (!track) return std::unexpected(track.error());
    run.tracks.push_back(std::move(*track));
  }
  return run;
}

std::string RoverImagesSummaryJson(const RoverImagesRun& run) {
  nlohmann::json j;
  j["kind"] = "rover_images";
  j["name"] = run.config.name;
  j["pairs"] = run.pairs;
  j["odometry"] = run.odometry;
  j["designated_px"] = {run.config.designated_px.x(), run.config.designated_px.y()};
  j["trackers"] = nlohmann::json::array();
  std::vector<std::string> notes;  // the reasons, for the terminal and report.md
  for (const auto& t : run.tracks) {
    nlohmann::json r = {{"tracker", t.tracker},
                        {"updates", t.updates},
                        {"found", t.found},
                        {"final_state", core::ToString(t.final_state)},
                        {"designation_error", t.designation_error},
                        {"designated_p_s_m", {t.designated_p_s.x(), t.designated_p_s.y(), t.designated_p_s.z()}}};
    if (!t.steps.empty()) {
      const auto& u = t.steps.back().update;
      r["final_left_px"] = {u.left_px.x(), u.left_px.y()};
      r["final_p_s_m"] = {u.p_s.x(), u.p_s.y(), u.p_s.z()};
      r["final_range_m"] = u.p_c.norm();
    }
    std::vector<double> ms;
    for (const auto& s : t.steps) ms.push_back(s.record.track_ms);
    r["ms_per_update"] = StatsJson(ms, false);
    j["trackers"].push_back(r);
    if (!t.designation_error.empty()) {
      notes.push_back(fmt::format("{}: not designated: {}", t.tracker, t.designation_error));
    } else if (!t.steps.empty() && !t.steps.back().update.loss.empty()) {
      const auto& u = t.steps.back().update;
      notes.push_back(fmt::format("{}: {} at the last pair: {}", t.tracker, core::ToString(u.status.state), u.loss));
    }
  }
  j["notes"] = notes;
  return j.dump(2) + "\n";
}

namespace {

std::string ImagesStopsCsv(const RoverImagesRun& run) {
  std::string csv = "tracker,pair,left_file,state,found," + UpdateCsvHeader() + ",p_s_x,p_s_y,p_s_z,ms\n";
  for (const auto& t : run.tracks) {
    for (const auto& s : t.steps) {
      const auto& u = s.update;
      csv += fmt::format("{},{},\"{}\",{},{},{},{:.4f},{:.4f},{:.4f},{:.3f}\n", t.tracker, s.pair,
                         s.left_file.filename().string(), ToString(s.record.state), u.target_found ? 1 : 0,
                         UpdateCsvColumns(u), u.p_s.x(), u.p_s.y(), u.p_s.z(), s.record.track_ms);
    }
  }
  return csv;
}

}  // namespace

std::expected<void, std::string> WriteRoverImagesOutputs(const RoverImagesRun& run,
                                                         const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "summary.json", RoverImagesSummaryJson(run)); !ok) return ok;
  if (auto ok = core::WriteFileAtomically(out_dir / "stops.csv", ImagesStopsCsv(run)); !ok) return ok;
  if (auto ok = WritePngAtomically(out_dir / "designation.png",
                                   WithCrosses(run.first_left, {{run.config.designated_px, cv::Scalar(0, 255, 255)}}));
      !ok)
    return ok;
  for (const auto& t : run.tracks) {
    const core::Vec2 px = t.steps.empty() ? run.config.designated_px : t.steps.back().update.left_px;
    const bool ok_state = t.final_state != core::TrackerState::kFailed;
    const auto image = WithCrosses(t.final_left, {{px, ok_state ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255)}});
    if (auto ok = WritePngAtomically(out_dir / fmt::format("final_{}.png", t.tracker), image); !ok) return ok;
    if (t.subframe_strip.empty()) continue;
    if (auto ok = WritePngAtomically(out_dir / fmt::format("subframes_{}.png", t.tracker), t.subframe_strip); !ok)
      return ok;
  }
  return {};
}

}  // namespace homing::scenarios
