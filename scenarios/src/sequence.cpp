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
#include "homing/scenarios/overlay.hpp"
#include "homing/tracker/edge/edge_tracker.hpp"
#include "run_summary.hpp"

namespace homing::scenarios {
namespace {

using core::kDeg;

bool IsPattern(const std::string& s) { return s.find('%') != std::string::npos; }

// The pattern's file for frame k ("" if the pattern is not a printf integer pattern).
std::string FrameFile(const std::string& pattern, int k) {
  try {
    return fmt::sprintf(pattern, k);
  } catch (const fmt::format_error&) {
    return {};
  }
}

bool IsImageFile(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* x : {".pgm", ".ppm", ".pnm", ".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"})
    if (e == x) return true;
  return false;
}

// The regular files of a folder that `keep` accepts, in name order (frame order for
// zero-padded numbering).
template <typename Keep>
std::vector<std::filesystem::path> FilesInNameOrder(const std::string& dir, Keep keep) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && keep(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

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
      raw = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
      if (raw.empty()) return std::unexpected(fmt::format("{}: not a readable image", p.string()));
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

}  // namespace

std::expected<void, std::string> SequenceConfig::Validate() const {
  if (images.empty()) return std::unexpected(std::string("images: required"));
  if (camera.empty()) return std::unexpected(std::string("camera: required"));
  if (models.empty()) return std::unexpected(std::string("models: at least one .cao is required"));
  if (initial_pose.empty()) return std::unexpected(std::string("initial_pose: required"));
  if (max_frames < 0 || first_frame < 0) return std::unexpected(std::string("first_frame, max_frames must be >= 0"));
  if (!(rate_hz > 0)) return std::unexpected(std::string("rate_hz must be positive"));
  return {};
}

std::expected<std::vector<core::SE3>, core::InputError> ReadPoseCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::unexpected(core::InputError{path, 0, 0, "", "cannot open the ground-truth CSV"});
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
  auto camera = core::ReadCamera(c.camera);
  if (!camera) return std::unexpected(core::Error::BadInput(camera.error()));
  tracker::edge::EdgeTrackerConfig tc;
  tc.constant_velocity = c.constant_velocity;
  tc.pyramid_levels = c.pyramid_levels;
  const models::LineModel* most_faces = nullptr;
  for (const SequenceModel& m : c.models) {
    auto model = models::ReadCao(m.cao);
    if (!model) return std::unexpected(core::Error::BadInput(model.error()));
    tracker::edge::ModelLevel level{m.name.empty() ? m.cao.stem().string() : m.name,
                                    std::move(*model),
                                    m.min_distance_m,
                                    m.max_distance_m,
                                    {},
                                    m.modalities,
                                    {}};
    level.params.sample_step_px = m.sample_step_px;
    level.params.search_range_px = m.search_range_px;
    level.params.max_iterations = m.max_iterations;
    tc.levels.push_back(std::move(level));
  }
  for (const auto& l : tc.levels)
    if (most_faces == nullptr || l.model.faces.size() > most_faces->faces.size()) most_faces = &l.model;
  // Visibility: the mesh if given, else the faces of the most detailed .cao.
  auto scene = models::RayScene::Create();
  if (!scene) return std::unexpected(core::Error::Internal(scene.error()));
  bool have_scene = false;
  if (!c.mesh.empty()) {
    auto mesh = models::LoadMesh(c.mesh);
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
  auto tracker = tracker::edge::EdgeTracker::Create(tc, *camera, have_scene ? &*scene : nullptr);
  if (!tracker) return std::unexpected(core::Error::BadInput(tracker.error()));
  auto start = core::ReadPoseFile(c.initial_pose);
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

  SequenceRun run{c, {}, 0, truth->given()};
  tracker->Initialize(*start);
  std::optional<OverlayVideo> video;
  cv::Mat grey;
  int index = 0;
  std::string last_model;
  for (int position = 0; c.max_frames == 0 || position < c.max_frames; ++position) {
    auto more = frames->Next(grey, index);
    if (!more) return std::unexpected(core::Error::BadInput(more.error()));
    if (!*more) break;
    if (grey.cols != camera->width_px() || grey.rows != camera->height_px()) {
      return std::unexpected(
          core::Error::BadInput(fmt::format("frame {}: {}x{} px, but the camera file says {}x{}", index, grey.cols,
                                            grey.rows, camera->width_px(), camera->height_px())));
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = tracker->Track(grey);
    SequenceFrame f;
    f.track_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    f.index = index;
    f.t_s = position / c.rate_hz;
    f.model = r.model;
    f.state = std::string(core::ToString(r.status.state));
    f.tracked = r.target_found;
    f.sites = r.sites;
    f.found = r.found;
    f.cMo_est = r.cMo;
    for (int i = 0; i < 6; ++i) f.cov_diag[i] = r.covariance(i, i);
    if (truth->given()) {
      auto gt = truth->At(index, position);
      if (!gt) return std::unexpected(core::Error::BadInput(gt.error()));
      f.cMo_true = *gt;
      const double d = gt->translation().norm();
      const core::Vec3 dt = r.cMo.translation() - gt->translation();
      for (int i = 0; i < 3; ++i) f.err_pct[i] = 100.0 * dt[i] / d;
      const core::Vec3 tu = core::LogSO3(r.cMo.rotation() * gt->rotation().transpose()) / kDeg;
      for (int i = 0; i < 3; ++i) f.err_deg[i] = tu[i];
    }
    if (!last_model.empty() && r.model != last_model) ++run.model_switches;
    last_model = r.model;
    if (!video_path.empty()) {
      if (!video) {
        auto v = OverlayVideo::Open(video_path, c.rate_hz, grey.size());
        if (!v) return std::unexpected(core::Error::Io(v.error()));
        video.emplace(std::move(*v));
      }
      cv::Mat canvas = ToBgr8(grey);
      DrawEdgeModel(canvas, tracker->modality(r.level), r.cMo, cv::Scalar(255, 200, 0));
      DrawSites(canvas, tracker->modality(r.level).sites());
      DrawCaption(canvas, fmt::format("frame {}  {}  {}  {}/{} sites", index, f.model, f.state, f.found, f.sites));
      video->Write(canvas);
    }
    run.frames.push_back(f);
  }
  if (video) {
    if (auto ok = video->Close(); !ok) return std::unexpected(core::Error::Io(ok.error()));
  }
  if (run.frames.empty())
    return std::unexpected(core::Error::BadInput(fmt::format("images: '{}' gave no frames", c.images)));
  return run;
}

std::string SequenceSummaryJson(const SequenceRun& run) {
  nlohmann::json j;
  j["kind"] = "sequence";
  j["name"] = run.config.name;
  j["frames"] = run.frames.size();
  int tracked = 0;
  std::vector<double> e[6], ms;
  for (const auto& f : run.frames) {
    tracked += f.tracked;
    ms.push_back(f.track_ms);
    for (int i = 0; i < 3; ++i) e[i].push_back(f.err_pct[i]), e[3 + i].push_back(f.err_deg[i]);
  }
  j["tracked_frames"] = tracked;
  j["model_switches"] = run.model_switches;
  if (run.has_ground_truth) {
    j["error"] = PoseErrorJson(e);
  }
  const nlohmann::json m = StatsJson(ms, false);
  j["ms_per_frame"] = {{"mean", m["mean"]}, {"std", m["sd"]}};
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteSequenceOutputs(const SequenceRun& run, const std::filesystem::path& out_dir) {
  std::string csv = "frame,t_s,model,tracked,state,sites,found,est_tx,est_ty,est_tz,est_tux,est_tuy,est_tuz";
  if (run.has_ground_truth)
    csv += ",gt_tx,gt_ty,gt_tz,gt_tux,gt_tuy,gt_tuz,err_x_pct,err_y_pct,err_z_pct,err_rx_deg,err_ry_deg,err_rz_deg";
  csv += ",var_vx,var_vy,var_vz,var_wx,var_wy,var_wz,ms\n";
  for (const auto& f : run.frames) {
    const core::Vec3 t = f.cMo_est.translation(), tu = f.cMo_est.ThetaU();
    csv += fmt::format("{},{:.4f},{},{},{},{},{},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f}", f.index, f.t_s, f.model,
                       f.tracked ? 1 : 0, f.state, f.sites, f.found, t.x(), t.y(), t.z(), tu.x(), tu.y(), tu.z());
    if (run.has_ground_truth && f.cMo_true) {
      const core::Vec3 g = f.cMo_true->translation(), gu = f.cMo_true->ThetaU();
      csv += fmt::format(",{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.7f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f}", g.x(),
                         g.y(), g.z(), gu.x(), gu.y(), gu.z(), f.err_pct[0], f.err_pct[1], f.err_pct[2], f.err_deg[0],
                         f.err_deg[1], f.err_deg[2]);
    }
    csv += fmt::format(",{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3e},{:.3f}\n", f.cov_diag[0], f.cov_diag[1],
                       f.cov_diag[2], f.cov_diag[3], f.cov_diag[4], f.cov_diag[5], f.track_ms);
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "frames.csv", csv); !ok) return ok;
  return core::WriteFileAtomically(out_dir / "summary.json", SequenceSummaryJson(run));
}

}  // namespace homing::scenarios
