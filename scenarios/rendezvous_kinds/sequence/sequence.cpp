#include "homing/scenarios/sequence.hpp"

#include <fmt/format.h>
#include <fmt/printf.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_io.hpp"
#include "homing/core/pose_io.hpp"
#include "homing/core/so3.hpp"
#include "homing/models/cao_io.hpp"
#include "homing/models/face_mesh.hpp"
#include "homing/models/mesh_io.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/scenarios/image_files.hpp"
#include "homing/scenarios/overlay.hpp"
#include "homing/scenarios/run_summary.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::scenarios {
namespace {

using core::kDeg;

// The frames of a pattern, a folder or a video, as 8-bit grey images.
class FrameSource {
 public:
  static std::expected<FrameSource, std::string> Open(const std::string& spec, int first_frame) {
    FrameSource s;
    s.spec_ = spec;
    s.next_ = first_frame;
    std::error_code ec;
    if (IsPattern(spec)) {
      s.kind_ = Kind::kPattern;
      const std::string first = FrameFile(spec, first_frame);
      if (first.empty())
        return std::unexpected(fmt::format("images: '{}' is not a printf pattern like img%04d.png", spec));
      if (!std::filesystem::exists(first, ec)) {
        return std::unexpected(fmt::format("images: '{}' (the first frame of '{}') does not exist", first, spec));
      }
    } else if (std::filesystem::is_directory(spec, ec)) {
      s.kind_ = Kind::kFolder;
      s.files_ = FilesInNameOrder(spec, IsImageFile);
      if (s.files_.empty()) return std::unexpected(fmt::format("images: folder '{}' holds no image files", spec));
    } else if (std::filesystem::exists(spec, ec)) {
      s.kind_ = Kind::kVideo;
      s.video_ = std::make_shared<cv::VideoCapture>(spec);
      if (!s.video_->isOpened()) return std::unexpected(fmt::format("images: cannot open the video '{}'", spec));
      s.next_ = 0;
    } else {
      return std::unexpected(fmt::format("images: '{}' is neither a printf pattern, a folder nor a file", spec));
    }
    return s;
  }

  // The next frame; false at the end. An unreadable frame is an error, not the end.
  std::expected<bool, std::string> Next(cv::Mat& grey, int& index) {
    cv::Mat raw;
    if (kind_ == Kind::kVideo) {
      if (!video_->read(raw)) return false;
    } else {
      std::filesystem::path p;
      if (kind_ == Kind::kPattern) {
        p = FrameFile(spec_, next_);
        std::error_code ec;
        if (!std::filesystem::exists(p, ec)) return false;
      } else {
        if (next_ >= static_cast<int>(files_.size())) return false;
        p = files_[next_];
      }
      auto read = ReadImage(p);
      if (!read) return std::unexpected(read.error());
      raw = *read;
    }
    if (raw.channels() == 3) {
      cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
    } else if (raw.channels() == 4) {
      cv::cvtColor(raw, grey, cv::COLOR_BGRA2GRAY);
    } else {
      grey = raw;
    }
    if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 257.0);
    index = next_++;
    return true;
  }

 private:
  enum class Kind { kPattern, kFolder, kVideo };
  Kind kind_ = Kind::kPattern;
  std::string spec_;
  std::vector<std::filesystem::path> files_;
  std::shared_ptr<cv::VideoCapture> video_;
  int next_ = 0;
};

// Ground truth for frame `index` (the pattern's number, or the position in a folder or CSV).
class GroundTruth {
 public:
  static std::expected<GroundTruth, std::string> Open(const std::string& spec) {
    GroundTruth g;
    g.spec_ = spec;
    std::error_code ec;
    if (spec.empty()) return g;
    if (IsPattern(spec)) {
      g.kind_ = Kind::kPattern;
    } else if (std::filesystem::is_directory(spec, ec)) {
      g.kind_ = Kind::kFolder;
      g.files_ = FilesInNameOrder(spec, [](const std::filesystem::path&) { return true; });
    } else {
      g.kind_ = Kind::kCsv;
      auto poses = ReadPoseCsv(spec);
      if (!poses) return std::unexpected(poses.error().ToString());
      g.poses_ = std::move(*poses);
    }
    return g;
  }
  bool given() const { return !spec_.empty(); }
  std::expected<core::SE3, std::string> At(int index, int position) const {
    if (kind_ == Kind::kCsv) {
      if (position >= static_cast<int>(poses_.size()))
        return std::unexpected(fmt::format("{}: no ground-truth row for frame {}", spec_, position));
      return poses_[position];
    }
    const std::filesystem::path p = kind_ == Kind::kPattern ? std::filesystem::path(FrameFile(spec_, index))
                                    : position < static_cast<int>(files_.size()) ? files_[position]
                                                                                 : std::filesystem::path();
    if (p.empty()) return std::unexpected(fmt::format("{}: no ground-truth file for frame {}", spec_, position));
    auto pose = core::ReadPoseFile(p);
    if (!pose) return std::unexpected(pose.error().ToString());
    return *pose;
  }

 private:
  enum class Kind { kPattern, kFolder, kCsv };
  Kind kind_ = Kind::kCsv;
  std::string spec_;
  std::vector<std::filesystem::path> files_;
  std::vector<core::SE3> poses_;
};

// The sequence kind on the one frame loop: frames read from the user's files, their
// ground truth where given, the tracked model drawn into the overlay video.
class SequenceKind {
 public:
  SequenceKind(const SequenceConfig& c, FrameSource& frames, GroundTruth& truth, int width_px, int height_px,
               std::filesystem::path video_path)
      : c_(c),
        frames_(frames),
        truth_(truth),
        width_px_(width_px),
        height_px_(height_px),
        video_path_(std::move(video_path)) {}

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::ModelTracker&) {
    cv::Mat grey;
    int index = 0;
    auto more = frames_.Next(grey, index);
    if (!more) return std::unexpected(core::Error::BadInput(more.error()));
    if (!*more) return std::nullopt;
    if (grey.cols != width_px_ || grey.rows != height_px_) {
      return std::unexpected(core::Error::BadInput(fmt::format("frame {}: {}x{} px, but the camera file says {}x{}",
                                                               index, grey.cols, grey.rows, width_px_, height_px_)));
    }
    AcquiredFrame frame{grey, k / c_.rate_hz, index, "", std::nullopt, std::nullopt};
    if (truth_.given()) {
      auto gt = truth_.At(index, k);
      if (!gt) return std::unexpected(core::Error::BadInput(gt.error()));
      frame.truth = Truth::Pose(*gt);
    }
    image_ = grey;
    return frame;
  }

  std::expected<bool, core::Error> Act(int, const tracker::ModelTracker& tracker, const tracker::TrackResult& r,
                                       const FrameRecord& f) {
    if (video_path_.empty()) return true;
    if (!video_) {
      auto v = OverlayVideo::Open(video_path_, c_.rate_hz, image_.size());
      if (!v) return std::unexpected(core::Error::Io(v.error()));
      video_.emplace(std::move(*v));
    }
    video_->Write(DrawTrackedFrame(
        image_, tracker, r.level, r.cMo,
        fmt::format("frame {}  {}  {}  {}/{} sites", f.index, f.model, ToString(f.state), f.found, f.sites)));
    return true;
  }

  std::expected<void, core::Error> Finish() { return OverlayVideo::CloseIfOpen(video_); }

 private:
  const SequenceConfig& c_;
  FrameSource& frames_;
  GroundTruth& truth_;
  int width_px_, height_px_;
  std::filesystem::path video_path_;
  std::optional<OverlayVideo> video_;
  cv::Mat image_;
};

}  // namespace

std::expected<void, core::InputError> SequenceConfig::Validate() const {
  if (images.empty()) return std::unexpected(core::FieldError("images", "required"));
  if (camera.empty()) return std::unexpected(core::FieldError("camera", "required"));
  if (models.empty()) return std::unexpected(core::FieldError("models", "at least one .cao is required"));
  if (initial_pose.empty()) return std::unexpected(core::FieldError("initial_pose", "required"));
  if (max_frames < 0 || first_frame < 0)
    return std::unexpected(core::FieldError(first_frame < 0 ? "first_frame" : "max_frames", "must be >= 0"));
  if (!(rate_hz > 0)) return std::unexpected(core::FieldError("rate_hz", "must be positive"));
  return {};
}

std::expected<std::vector<core::SE3>, core::InputError> ReadPoseCsv(const std::filesystem::path& path) {
  auto text = core::ReadTextFile(path);
  if (!text) return std::unexpected(core::InputError{path, 0, 0, "", text.error()});
  std::istringstream in(*text);
  std::vector<core::SE3> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    while (!cells.empty() && cells.back().find_first_not_of(" \t\r") == std::string::npos) cells.pop_back();
    if (cells.empty()) continue;
    std::string text;
    std::size_t first = 0;
    if (cells.size() == 7 || cells.size() == 13 || cells.size() == 17) first = 1;  // a frame-index column
    for (std::size_t i = first; i < cells.size(); ++i) text += cells[i] + " ";
    auto pose = core::ParsePose(text, path);
    if (!pose) {
      if (out.empty() && line_no == 1) continue;  // a header line
      core::InputError e = pose.error();
      e.line = line_no;
      e.column = 0;
      return std::unexpected(e);
    }
    out.push_back(*pose);
  }
  if (out.empty()) return std::unexpected(core::InputError{path, 0, 0, "", "no pose rows"});
  return out;
}

std::expected<SequenceRun, core::Error> RunSequence(const SequenceConfig& c, const std::filesystem::path& video_path) {
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  auto camera =
      c.opened_camera ? std::expected<core::Camera, core::InputError>(*c.opened_camera) : core::ReadCamera(c.camera);
  if (!camera) return std::unexpected(core::Error::BadInput(camera.error()));
  tracker::ModelTrackerConfig tc;
  tc.constant_velocity = c.constant_velocity;
  tc.pyramid_levels = c.pyramid_levels;
  c.health.ApplyTo(tc);
  const models::LineModel* most_faces = nullptr;
  auto levels = ReadModelLevels(c.models);
  if (!levels) return std::unexpected(levels.error());
  tc.levels = std::move(*levels);
  for (const auto& l : tc.levels)
    if (most_faces == nullptr || l.model.faces.size() > most_faces->faces.size()) most_faces = &l.model;
  // Visibility: the mesh if given, else the faces of the most detailed .cao.
  auto scene = models::RayScene::Create();
  if (!scene) return std::unexpected(core::Error::Internal(scene.error()));
  bool have_scene = false;
  if (!c.mesh.empty()) {
    auto mesh = c.opened_mesh ? std::expected<models::TriangleMesh, core::InputError>(*c.opened_mesh)
                              : models::LoadMesh(c.mesh);
    if (!mesh) return std::unexpected(core::Error::BadInput(mesh.error()));
    if (auto ok = scene->AddObject(std::make_shared<const models::TriangleMesh>(std::move(*mesh)), core::SE3()); !ok)
      return std::unexpected(core::Error::BadInput(ok.error()));
    have_scene = true;
  } else if (most_faces != nullptr && !most_faces->faces.empty()) {
    if (auto ok = scene->AddObject(std::make_shared<const models::TriangleMesh>(models::MeshFromFaces(*most_faces)),
                                   core::SE3());
        !ok)
      return std::unexpected(core::Error::BadInput(ok.error()));
    have_scene = true;
  }
  scene->Commit();
  auto tracker = tracker::ModelTracker::Create(tc, *camera, have_scene ? &*scene : nullptr);
  if (!tracker) return std::unexpected(core::Error::BadInput(tracker.error()));
  auto start = c.opened_initial_pose ? std::expected<core::SE3, core::InputError>(*c.opened_initial_pose)
                                     : core::ReadPoseFile(c.initial_pose);
  if (!start) return std::unexpected(core::Error::BadInput(start.error()));
  if (!(start->translation().z() > 0)) {
    return std::unexpected(
        core::Error::BadInput(fmt::format("{}: initial_pose: the target is behind the camera (z = {:.4f} m)",
                                          c.initial_pose.string(), start->translation().z())));
  }
  auto frames = FrameSource::Open(c.images, c.first_frame);
  if (!frames) return std::unexpected(core::Error::BadInput(frames.error()));
  auto truth = GroundTruth::Open(c.ground_truth);
  if (!truth) return std::unexpected(core::Error::BadInput(truth.error()));

  tracker->Initialize(core::PerturbPose(*start, c.initial_error, 0));
  SequenceKind kind(c, *frames, *truth, camera->width_px(), camera->height_px(), video_path);
  auto records = RunTrackingLoop(kind, *tracker, c.max_frames);
  if (!records) return std::unexpected(records.error());
  if (auto ok = kind.Finish(); !ok) return std::unexpected(ok.error());
  if (records->empty())
    return std::unexpected(core::Error::BadInput(fmt::format("images: '{}' gave no frames", c.images)));
  SequenceRun run{c, std::move(*records), 0, truth->given()};
  run.model_switches = ModelSwitches(run.frames);
  return run;
}

std::string SequenceSummaryJson(const SequenceRun& run) {
  nlohmann::json j = TrackingSummaryJson(run.frames);
  j["kind"] = "sequence";
  j["name"] = run.config.name;
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteSequenceOutputs(const SequenceRun& run, const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "frames.csv", FramesCsv(run.frames)); !ok) return ok;
  return core::WriteFileAtomically(out_dir / "summary.json", SequenceSummaryJson(run));
}

}  // namespace homing::scenarios
