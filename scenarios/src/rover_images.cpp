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
#include "homing/core/types.hpp"
#include "image_files.hpp"
#include "rover_products.hpp"
#include "run_summary.hpp"

namespace homing::scenarios {
namespace {

using core::SE3;
using core::Vec3;
using tracker::target::VisualTargetTracker;
using tracker::target::VisualTargetUpdate;

std::expected<std::vector<std::filesystem::path>, std::string> ListImages(const std::string& spec, int first,
                                                                          int max_files, const char* field) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  if (IsPattern(spec)) {
    for (int k = first; static_cast<int>(files.size()) < max_files; ++k) {
      const std::string f = FrameFile(spec, k);
      if (f.empty())
        return std::unexpected(fmt::format("{}: '{}' is not a printf pattern like l%04d.png", field, spec));
      if (!std::filesystem::exists(f, ec)) break;
      files.emplace_back(f);
    }
  } else if (std::filesystem::is_directory(spec, ec)) {
    files = FilesInNameOrder(spec, IsImageFile);
    if (static_cast<int>(files.size()) > max_files) files.resize(static_cast<std::size_t>(max_files));
  } else {
    return std::unexpected(fmt::format("{}: '{}' is neither a printf pattern nor a folder", field, spec));
  }
  if (files.empty()) return std::unexpected(fmt::format("{}: no images in '{}'", field, spec));
  return files;
}

// Any bit depth and channel count as grey CV_32F in [0, 1] of the type's range (NCC does
// not mind the gain, so a 12-bit image stored in 16 bits needs no rescaling).
std::expected<cv::Mat, std::string> ReadGrey(const std::filesystem::path& path, int width_px, int height_px) {
  cv::Mat raw = cv::imread(path.string(), cv::IMREAD_UNCHANGED), grey, out;
  if (raw.empty()) return std::unexpected(fmt::format("{}: cannot be read as an image", path.string()));
  if (raw.channels() == 3 || raw.channels() == 4)
    cv::cvtColor(raw, grey, raw.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  else
    grey = raw;
  const double scale = grey.depth() == CV_8U ? 1.0 / 255.0 : grey.depth() == CV_16U ? 1.0 / 65535.0 : 1.0;
  if (grey.depth() != CV_8U && grey.depth() != CV_16U && grey.depth() != CV_32F)
    return std::unexpected(fmt::format("{}: only 8-bit, 16-bit and float images are read", path.string()));
  grey.convertTo(out, CV_32F, scale);
  if (out.cols != width_px || out.rows != height_px) {
    return std::unexpected(fmt::format("{}: {}x{} pixels, but the calibration is {}x{}", path.string(), out.cols,
                                       out.rows, width_px, height_px));
  }
  return out;
}

// A CAHVOR model moved by sMr: its vectors rotated, its centre moved (seed 001 4.3: the
// stop's models in the site frame).
core::CahvorCamera Placed(const SE3& sMr, core::CahvorCamera m) {
  const core::Mat3 R = sMr.rotation();
  m.cahv.C = sMr * m.cahv.C;
  m.cahv.A = R * m.cahv.A, m.cahv.H = R * m.cahv.H, m.cahv.V = R * m.cahv.V, m.O = R * m.O;
  return m;
}

// A camera file as a CAHVOR model in the rover frame: JPL models as they are (CAHV with
// no distortion), pinholes placed at rMc.
std::expected<core::CahvorCamera, std::string> ReadRoverCamera(const std::filesystem::path& path, const SE3& rMc) {
  const std::string ext = path.extension().string();
  if (ext == ".cahv" || ext == ".cahvor" || ext == ".cahvore" || ext == ".cmod") {
    auto m = core::ReadJplCameraModel(path);
    if (!m) return std::unexpected(m.error().ToString());
    if (const auto* cahv = std::get_if<core::CahvCamera>(&*m)) return core::CahvorCamera{*cahv, cahv->A, Vec3::Zero()};
    if (const auto* cahvor = std::get_if<core::CahvorCamera>(&*m)) return *cahvor;
    return std::unexpected(fmt::format("{}: a CAHVORE model (the target tracker takes CAHV or CAHVOR)", path.string()));
  }
  auto pinhole = core::ReadPinholeCamera(path);
  if (!pinhole) return std::unexpected(pinhole.error().ToString());
  auto m = core::PinholeToCahvor(*pinhole, rMc);
  if (!m) return std::unexpected(fmt::format("{}: {}", path.string(), m.error()));
  return *m;
}

std::expected<std::pair<core::CahvorCamera, core::CahvorCamera>, std::string> ReadCalibration(
    const RoverImagesConfig& c) {
  core::Mat3 body_to_camera;  // camera z forward (rover x), x right (-y), y down (-z)
  body_to_camera.col(0) = Vec3(0, -1, 0), body_to_camera.col(1) = Vec3(0, 0, -1), body_to_camera.col(2) = Vec3(1, 0, 0);
  const SE3 rMl(core::ExpSO3(Vec3(0, c.mount_tilt_deg * core::kDeg, 0)) * body_to_camera, Vec3(0, 0, c.mount_height_m));
  const SE3 lMr_cam = SE3(c.right_R, c.right_T_m).Inverse();  // p_left = R^T (p_right - T)
  auto left = ReadRoverCamera(c.left_camera, rMl);
  if (!left) return std::unexpected(left.error());
  auto right = ReadRoverCamera(c.right_camera, rMl * lMr_cam);
  if (!right) return std::unexpected(right.error());
  if (left->cahv.width_px != right->cahv.width_px || left->cahv.height_px != right->cahv.height_px)
    return std::unexpected(std::string("calibration: the left and right cameras differ in image size"));
  return std::pair{*left, *right};
}

// The rover's pose at each pair in the first pair's rover frame, from the odometry's
// per-step changes (dx, dy, dz in the previous rover frame; roll, pitch, yaw in deg).
std::expected<std::vector<SE3>, std::string> ReadOdometry(const std::filesystem::path& path, std::size_t pairs) {
  std::vector<SE3> poses{SE3()};
  if (path.empty()) return std::vector<SE3>(pairs, SE3());
  std::ifstream in(path);
  if (!in) return std::unexpected(fmt::format("{}: cannot be read", path.string()));
  std::string line;
  for (int n = 1; std::getline(in, line) && poses.size() <= pairs; ++n) {
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double v[6];
    for (double& x : v)
      if (!(fields >> x) || !std::isfinite(x))
        return std::unexpected(
            fmt::format("{}:{}: needs six numbers dx_m,dy_m,dz_m,droll_deg,dpitch_deg,dyaw_deg", path.string(), n));
    const core::Mat3 R = core::ExpSO3(Vec3(0, 0, v[5] * core::kDeg)) * core::ExpSO3(Vec3(0, v[4] * core::kDeg, 0)) *
                         core::ExpSO3(Vec3(v[3] * core::kDeg, 0, 0));
    poses.push_back(poses.back() * SE3(R, Vec3(v[0], v[1], v[2])));
  }
  if (poses.size() != pairs) {
    return std::unexpected(fmt::format("{}: {} steps of odometry for {} pairs (one per step: pairs - 1)", path.string(),
                                       poses.size() - 1, pairs));
  }
  return poses;
}

struct PairSet {
  std::vector<std::filesystem::path> left, right;
  std::vector<SE3> sMr;  // the rover at each pair
  core::CahvorCamera left_r, right_r;
};

std::expected<tracker::target::StereoStop, core::Error> ReadStop(const PairSet& s, std::size_t k) {
  const int w = s.left_r.cahv.width_px, h = s.left_r.cahv.height_px;
  auto l = ReadGrey(s.left[k], w, h);
  if (!l) return std::unexpected(core::Error::BadInput(l.error()));
  auto r = ReadGrey(s.right[k], w, h);
  if (!r) return std::unexpected(core::Error::BadInput(r.error()));
  return tracker::target::StereoStop{*l, *r, Placed(s.sMr[k], s.left_r), Placed(s.sMr[k], s.right_r)};
}

// The pairs after the first through one configuration, as a kind of the one frame loop.
struct ImagesKind {
  const PairSet& pairs;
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

std::expected<RoverImagesTrack, core::Error> TrackPairs(const PairSet& pairs, const tracker::target::StereoStop& first,
                                                        const RoverImagesConfig& c, const RoverTrackerConfig& cfg) {
  RoverImagesTrack track;
  track.tracker = cfg.name;
  track.final_left = first.left;
  tracker::target::VisualTargetTrackerParams params = cfg.params;
  if (c.odometry.empty()) params.point.slip_mean = 1.0, params.point.slip_sigma = 0.0;
  auto t = VisualTargetTracker::Designate(first, c.designated_px, params);
  if (!t) {
    track.designation_error = t.error(), track.final_state = "FAILED";
    return track;
  }
  track.designated_p_s = t->target_s();
  ImagesKind kind{pairs, !c.odometry.empty(), c.max_step_m, track, {}, {}};
  auto frames = RunTrackingLoop(kind, *t);
  if (!frames) return std::unexpected(frames.error());
  track.final_state = std::string(core::ToString(t->status().state));
  track.subframe_strip = SubframeStrip(kind.subframes, cfg.params.template_px);
  return track;
}

}  // namespace

std::expected<void, std::string> RoverImagesConfig::Validate() const {
  if (left.empty() || right.empty()) return std::unexpected(std::string("left and right: required"));
  if (left_camera.empty() || right_camera.empty())
    return std::unexpected(std::string("calibration.left and calibration.right: required"));
  if (max_pairs < 2) return std::unexpected(fmt::format("max_pairs must be >= 2 (got {})", max_pairs));
  if (!(max_step_m > 0.0 && max_step_m <= 100.0))
    return std::unexpected(fmt::format("max_step_m must be in (0, 100] (got {})", max_step_m));
  if (!(std::abs(right_R.determinant() - 1.0) < 1e-6 && (right_R * right_R.transpose()).isIdentity(1e-6)))
    return std::unexpected(std::string("calibration.R must be a rotation matrix"));
  if (!(right_T_m.norm() > 1e-3)) return std::unexpected(std::string("calibration.T must give a baseline > 1 mm"));
  for (const auto& t : trackers)
    if (auto ok = t.params.Validate(); !ok) return std::unexpected(fmt::format("tracker {}: {}", t.name, ok.error()));
  return {};
}

std::expected<RoverImagesRun, core::Error> RunRoverImages(const RoverImagesConfig& config) {
  RoverImagesRun run;
  run.config = config;
  if (run.config.trackers.empty()) run.config.trackers = {FlownTracker()};
  const RoverImagesConfig& c = run.config;
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  PairSet pairs;
  auto left = ListImages(c.left, c.first_pair, c.max_pairs, "left");
  auto right = ListImages(c.right, c.first_pair, c.max_pairs, "right");
  if (!left || !right) return std::unexpected(core::Error::BadInput(left ? right.error() : left.error()));
  if (left->size() != right->size() || left->size() < 2) {
    return std::unexpected(core::Error::BadInput(
        fmt::format("{} left and {} right images: a stereo sequence needs as many of each, at least 2", left->size(),
                    right->size())));
  }
  pairs.left = std::move(*left), pairs.right = std::move(*right);
  auto cams = ReadCalibration(c);
  if (!cams) return std::unexpected(core::Error::BadInput(cams.error()));
  pairs.left_r = cams->first, pairs.right_r = cams->second;
  auto poses = ReadOdometry(c.odometry, pairs.left.size());
  if (!poses) return std::unexpected(core::Error::BadInput(poses.error()));
  pairs.sMr = std::move(*poses);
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
  for (const auto& t : run.tracks) {
    nlohmann::json r = {{"tracker", t.tracker},
                        {"updates", t.updates},
                        {"found", t.found},
                        {"final_state", t.final_state},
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
  }
  return j.dump(2) + "\n";
}

namespace {

std::string ImagesStopsCsv(const RoverImagesRun& run) {
  std::string csv = "tracker,pair,left_file,state,found," + UpdateCsvHeader() + ",p_s_x,p_s_y,p_s_z,ms\n";
  for (const auto& t : run.tracks) {
    for (const auto& s : t.steps) {
      const auto& u = s.update;
      csv += fmt::format("{},{},\"{}\",{},{},{},{:.4f},{:.4f},{:.4f},{:.3f}\n", t.tracker, s.pair,
                         s.left_file.filename().string(), s.record.state, u.target_found ? 1 : 0, UpdateCsvColumns(u),
                         u.p_s.x(), u.p_s.y(), u.p_s.z(), s.record.track_ms);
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
    const bool ok_state = t.final_state != "FAILED";
    const auto image = WithCrosses(t.final_left, {{px, ok_state ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255)}});
    if (auto ok = WritePngAtomically(out_dir / fmt::format("final_{}.png", t.tracker), image); !ok) return ok;
    if (t.subframe_strip.empty()) continue;
    if (auto ok = WritePngAtomically(out_dir / fmt::format("subframes_{}.png", t.tracker), t.subframe_strip); !ok)
      return ok;
  }
  return {};
}

}  // namespace homing::scenarios
