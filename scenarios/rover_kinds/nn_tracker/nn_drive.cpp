#include "homing/scenarios/nn_drive.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <tuple>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "homing/core/look_at.hpp"
#include "homing/core/pinhole_camera.hpp"
#include "homing/core/so3.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/servo/proportional_steering.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/target/ncc.hpp"
#include "homing/tracker/target/two_feature_range.hpp"

namespace homing::scenarios {
namespace {

using core::kDeg;
using core::SE3;
using core::Vec2;
using core::Vec3;

// The body-fixed forward camera: its model, its pose on the body, its frames (CV_8U).
struct ForwardCamera {
  explicit ForwardCamera(const ForwardCameraConfig& c) : config(c), renderer(core::Camera(Pinhole(c))) {
    pinhole = Pinhole(c);
    const Vec3 eye(c.forward_m, 0.0, c.height_m), ahead(std::cos(c.tilt_deg * kDeg), 0, -std::sin(c.tilt_deg * kDeg));
    rMc = core::LookAt(eye, eye + ahead, Vec3(0, 0, 1));
  }
  static core::PinholeCamera Pinhole(const ForwardCameraConfig& c) {
    core::PinholeCamera p;
    p.width_px = c.width_px, p.height_px = c.height_px;
    p.fx = p.fy = 0.5 * c.width_px / std::tan(0.5 * c.hfov_deg * kDeg);
    p.cx = (c.width_px - 1) / 2.0, p.cy = (c.height_px - 1) / 2.0;
    return p;
  }
  cv::Mat Frame(const sim::RoverWorld& world, const SE3& sMr, std::uint64_t seed, int k) {
    sim::SensorModel sensor;
    sensor.seed = seed, sensor.frame_index = static_cast<std::uint64_t>(k);
    sensor.read_noise_electrons = config.read_noise_electrons;
    sensor.electrons_per_radiance = config.electrons_per_radiance;
    renderer.Render(world.scene(), sMr * rMc, world.lighting(), sensor, buffers);
    return buffers.image.clone();
  }
  std::optional<Vec2> Project(const SE3& sMr, const Vec3& p_s) const {
    const auto p = pinhole.Project((sMr * rMc).Inverse() * p_s);
    if (!p) return std::nullopt;
    return p->pixel;
  }
  ForwardCameraConfig config;
  core::PinholeCamera pinhole;
  SE3 rMc;
  sim::Renderer renderer;
  sim::RenderOutput buffers;
};

// One frame as the trackers see it, built once and shared by both features: reduced by
// the target's growth (scale: D0 / D*, 1 unknown) with its prefix sums for the RBF
// trackers, reduced in [0, 1] floats for NCC.
class TrackFrame {
 public:
  TrackFrame(const cv::Mat& grey8, double scale) : grey8_(grey8), scale_(std::clamp(scale, 1.0, 8.0)) {}
  double scale() const { return scale_; }
  const tracker::target::RbfFrame& Rbf() {
    if (!rbf_) rbf_.emplace(grey8_, scale_);
    return *rbf_;
  }
  const cv::Mat& NccFloat() {
    if (ncc_.empty()) {
      cv::Mat f;
      grey8_.convertTo(f, CV_32F, 1.0 / 255.0);
      if (scale_ > 1.0)
        cv::resize(f, ncc_, cv::Size(), 1.0 / scale_, 1.0 / scale_, cv::INTER_AREA);
      else
        ncc_ = f;
    }
    return ncc_;
  }

 private:
  const cv::Mat& grey8_;
  double scale_;
  std::optional<tracker::target::RbfFrame> rbf_;
  cv::Mat ncc_;
};

// One designated feature through the tracker under test.
class PointTrack {
 public:
  virtual ~PointTrack() = default;
  struct Result {
    bool found = false;
    Vec2 px = Vec2::Zero();
    int hits = 0, neurons = 0;
  };
  virtual Result Update(TrackFrame& frame) = 0;
};

class RbfPoint final : public PointTrack {
 public:
  explicit RbfPoint(tracker::target::RbfTracker t) : t_(std::move(t)) {}
  Result Update(TrackFrame& frame) override {
    const auto u = t_.Update(frame.Rbf());
    return {u.found, u.center_px, u.hits, u.neurons};
  }

 private:
  tracker::target::RbfTracker t_;
};

// The NCC tracker at frame rate: the template replaced at each tracked frame (seed 001's
// practice), searched over the same region as the RBF tracker's on the frame reduced by
// the same scale, lost under the score.
class NccPoint final : public PointTrack {
 public:
  NccPoint(const cv::Mat& grey8, const Vec2& px, const NnDriveConfig& c) : px_(px), c_(c) {
    TrackFrame first(grey8, 1.0);
    templ_ = Cut(first.NccFloat(), px_);
  }
  Result Update(TrackFrame& frame) override {
    const double s = frame.scale();
    const cv::Mat& f = frame.NccFloat();
    tracker::target::NccParams p;
    p.search_px = 2 * c_.rbf.search_radius_px + c_.ncc_template_px, p.levels = 1;
    p.subpixel = tracker::target::NccParams::Subpixel::kBiquadratic;
    const Vec2 at = (px_ + Vec2::Constant(0.5)) / s - Vec2::Constant(0.5);
    const auto m = tracker::target::MatchNcc(f, templ_, at, p);
    if (!m || !(m->score >= c_.ncc_min_score)) return {false, px_, m ? int(100 * m->score) : 0, 0};
    px_ = (m->center_px + Vec2::Constant(0.5)) * s - Vec2::Constant(0.5);
    templ_ = Cut(f, m->center_px);
    return {true, px_, int(100 * m->score), 0};
  }

 private:
  cv::Mat Cut(const cv::Mat& f, const Vec2& at) const {
    cv::Mat t;
    cv::getRectSubPix(f, cv::Size(c_.ncc_template_px, c_.ncc_template_px), cv::Point2f(at.x(), at.y()), t);
    return t;
  }
  Vec2 px_;
  const NnDriveConfig& c_;
  cv::Mat templ_;
};

std::expected<std::unique_ptr<PointTrack>, core::Error> MakeTrack(const std::string& extractor, const cv::Mat& grey8,
                                                                  const Vec2& px, const NnDriveConfig& c) {
  if (extractor == "NCC") return std::make_unique<NccPoint>(grey8, px, c);
  tracker::target::RbfTrackerParams p = c.rbf;
  auto e = tracker::target::ParseProfileExtractor(extractor);
  if (!e) return std::unexpected(core::Error::BadInput(e.error()));
  p.extractor = *e;
  auto t = tracker::target::RbfTracker::Start(grey8, px, p);
  if (!t) return std::unexpected(core::Error::BadInput("the designated feature: " + t.error()));
  return std::make_unique<RbfPoint>(std::move(*t));
}

// The two features, left and right of the rock's centre across the line of sight, on the
// rock (by ray casts: scenario input, like a scientist's pick), and their distance (the
// seed's premise, known from a stereo map; simulated from the truth).
struct Designation {
  Vec3 p1_s = Vec3::Zero(), p2_s = Vec3::Zero();
  Vec2 px1 = Vec2::Zero(), px2 = Vec2::Zero();
  double distance_m = 0.0;
};

double Horizontal(const Vec3& a, const Vec3& b) { return (a - b).head<2>().norm(); }

std::optional<Designation> Designate(const sim::RoverWorld& world, const ForwardCamera& cam, const SE3& sMr,
                                     const NnDriveConfig& c) {
  const Vec3 rock = world.RockCentre(c.target_rock), eye = (sMr * cam.rMc).translation();
  const Vec3 sight = Vec3(rock.x() - eye.x(), rock.y() - eye.y(), 0).normalized();
  const Vec3 lateral(-sight.y(), sight.x(), 0);  // to the left
  Designation d;
  for (int side = 0; side < 2; ++side) {  // 1: the left feature (smaller x in the image), 2: the right
    const Vec3 aim = rock + (side == 0 ? 1.0 : -1.0) * c.feature_half_separation_m * lateral;
    const auto hit = world.Intersect(eye, (aim - eye).normalized());
    if (!hit || hit->rock != c.target_rock) return std::nullopt;
    const auto px = cam.Project(sMr, hit->p_s);
    if (!px) return std::nullopt;
    (side == 0 ? d.p1_s : d.p2_s) = hit->p_s, (side == 0 ? d.px1 : d.px2) = *px;
  }
  d.distance_m = Horizontal(eye, 0.5 * (d.p1_s + d.p2_s));
  return d;
}

double RollRad(const SE3& sMr) {
  const core::Mat3& R = sMr.rotation();
  return std::atan2(R(2, 1), R(2, 2));
}

// The rover's true planar state and its encoders.
struct Drive {
  double x = 0, y = 0, heading = 0, wheel_m = 0, true_m = 0;
};

// One frame's indicators from the two tracks (and the scores from the truth).
NnDriveFrame Measure(int k, const PointTrack::Result& a, const PointTrack::Result& b, const SE3& sMr,
                     const ForwardCamera& cam, const Designation& d, const tracker::target::TwoFeatureRange& range,
                     const Drive& drive, const NnDriveFrame* last) {
  NnDriveFrame f;
  f.frame = k, f.p1_px = a.px, f.p2_px = b.px, f.hits1 = a.hits, f.hits2 = b.hits, f.lost = !a.found || !b.found;
  f.neurons = a.neurons + b.neurons;
  f.roll_deg = RollRad(sMr) / kDeg;  // the accelerometer's roll (simulated from the truth)
  const auto g = tracker::target::MeasureTwoFeatures(a.px, b.px, RollRad(sMr));
  f.dx_px = g.dx_px, f.dy_px = g.dy_px, f.roll_residual_px = g.roll_residual_px;
  f.dy_slope_px = last ? f.dy_px - last->dy_px : 0.0;
  if (!f.lost) {
    if (const auto ds = range.SmallAngleDistanceM(f.dx_px)) f.d_star_m = *ds;
  }
  f.wheel_distance_m = drive.wheel_m;
  f.vision_distance_m = f.d_star_m > 0 ? d.distance_m - f.d_star_m : (last ? last->vision_distance_m : 0.0);
  // Scoring.
  const Vec3 eye = (sMr * cam.rMc).translation();
  f.true_distance_m = Horizontal(eye, 0.5 * (d.p1_s + d.p2_s)), f.true_travelled_m = drive.true_m;
  const auto t1 = cam.Project(sMr, d.p1_s), t2 = cam.Project(sMr, d.p2_s);
  f.error1_px = t1 ? (a.px - *t1).norm() : 1e9, f.error2_px = t2 ? (b.px - *t2).norm() : 1e9;
  return f;
}

// The command of one frame (the steering angle and the signed step) carried out with slip
// and the heading error: a bicycle model of the wheelbase, the heading turning by
// step tan(alpha) / wheelbase (alpha > 0 turns right: the counter-clockwise heading falls).
void Move(Drive& drive, double steer_rad, double step_m, double wheelbase_m, std::mt19937_64& rng,
          const NnDriveSurface& s, const NnDriveConfig& c) {
  std::normal_distribution<double> slip(s.slip_mean, s.slip_sigma), heading(0.0, c.heading_sigma_deg * kDeg);
  const double alpha = std::clamp(steer_rad, -c.max_steering_deg * kDeg, c.max_steering_deg * kDeg);
  const double moved = (1.0 - std::clamp(slip(rng), 0.0, 1.0)) * step_m;
  drive.heading += -moved * std::tan(alpha) / wheelbase_m + heading(rng);
  drive.x += moved * std::cos(drive.heading), drive.y += moved * std::sin(drive.heading);
  drive.wheel_m += std::abs(step_m), drive.true_m += std::abs(moved);
}

struct RunSetup {
  sim::RoverWorld world;
  Drive start;
};

std::expected<RunSetup, core::Error> Setup(const NnDriveConfig& c, const NnDriveSurface& s, int run,
                                           std::mt19937_64& rng) {
  sim::RoverWorldParams wp = c.world;
  wp.terrain.type = s.terrain, wp.terrain.slope_deg = s.slope_deg, wp.terrain.seed = c.world.terrain.seed + 17 * run;
  auto world = sim::RoverWorld::Create(wp);
  if (!world) return std::unexpected(core::Error::BadInput("world: " + world.error()));
  const Vec3 rock = world->RockCentre(c.target_rock);
  std::uniform_real_distribution<double> bearing(-c.start_bearing_deg, c.start_bearing_deg);
  Drive d;  // on the rock's -x side (uphill ahead on the inclines), the rock off the heading
  d.x = rock.x() - c.start_distance_m - c.camera.forward_m, d.y = rock.y();
  d.heading = bearing(rng) * kDeg;
  return RunSetup{std::move(*world), d};
}

// Keeps the frame and its true projections when recording.
void Record(NnDriveRecording* record, const cv::Mat& img, const ForwardCamera& cam, const SE3& sMr,
            const Designation& d) {
  if (!record) return;
  const Vec2 none = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  record->frames.push_back(img);
  record->true1_px.push_back(cam.Project(sMr, d.p1_s).value_or(none));
  record->true2_px.push_back(cam.Project(sMr, d.p2_s).value_or(none));
}

// The two features' trackers, updated on every frame.
struct FeaturePair {
  std::unique_ptr<PointTrack> t1, t2;
};

// One frame's tracking: the two features' results and their indicators.
struct NnStep {
  NnDriveFrame frame;
  int found = 0;  // features found (of 2)
  const std::string* extractor = nullptr;
};

// The one recorder's record of a drive frame: the range D* to the features as the point
// estimate (along the camera's axis, no rotation), both features found or not.
FrameRecord RecordFrame(int k, const AcquiredFrame& acquired, const NnStep& step, double track_ms) {
  const NnDriveFrame& n = step.frame;
  FrameRecord f;
  f.index = acquired.source_index >= 0 ? acquired.source_index : k;
  f.t_s = acquired.t_s;
  f.phase = acquired.phase;
  f.model = *step.extractor;
  f.state = n.lost ? FrameState::kLost : FrameState::kNormal;
  f.tracked = !n.lost;
  f.sites = 2;
  f.found = step.found;
  f.estimate = Estimate::Point(Vec3(0.0, 0.0, n.d_star_m), core::Mat3::Zero());
  f.distance_m = n.true_distance_m;  // scoring: the truth's
  f.err_pct[2] = n.d_star_m > 0 ? 100.0 * (n.d_star_m - n.true_distance_m) / n.true_distance_m : 0.0;
  f.track_ms = track_ms;
  return f;
}

// A continuous drive as a kind of the one frame loop: Acquire carries out the last
// command (steering and step, with slip) and renders the frame; Track updates both
// features and measures dX, dY and D*; Act steers, and ends the drive at the goal, on a
// loss it cannot recover, or on a stop reaction.
class NnDriveKind {
 public:
  struct Start {
    const sim::RoverWorld& world;
    ForwardCamera& cam;  // renders (its buffers are reused)
    const Designation& d;
    const tracker::target::TwoFeatureRange& range;
    double k2;
  };
  NnDriveKind(const NnDriveConfig& c, const NnDriveSurface& s, const std::string& extractor, Start start, Drive drive,
              std::mt19937_64& rng, NnDriveRecording* record, NnDriveRun& out)
      : c_(c), s_(s), extractor_(extractor), w_(start), drive_(drive), rng_(rng), record_(record), out_(out) {
    const NnDriveFrame& f0 = out_.frames.back();
    steer_ = servo::ProportionalSteeringRad(std::vector<Vec2>{f0.p1_px, f0.p2_px}, w_.cam.pinhole.cx, c_.k1, w_.k2);
    out_.frames.back().steering_rad = steer_;
    step_ = c_.speed_m_s / c_.frame_rate_hz;
  }

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, const FeaturePair&) {
    if (k >= c_.max_frames) return std::nullopt;
    Move(drive_, steer_, step_, w_.world.params().body.wheelbase_m, rng_, s_, c_);
    sMr_ = w_.world.SettledPose(drive_.x, drive_.y, drive_.heading);
    AcquiredFrame f;
    f.image = w_.cam.Frame(w_.world, sMr_, out_.seed, k + 1);
    f.source_index = k + 1;
    f.t_s = (k + 1) / c_.frame_rate_hz;
    f.phase = "drive";
    Record(record_, f.image, w_.cam, sMr_, w_.d);
    return f;
  }

  NnStep Track(FeaturePair& t, const AcquiredFrame& f) {
    const auto t0 = std::chrono::steady_clock::now();
    // The target's growth since the designation, from the last D* (vision only).
    const double last_d = out_.frames.back().d_star_m > 0 ? out_.frames.back().d_star_m : 0.0;
    scale_ = last_d > 0 ? std::max(1.0, w_.d.distance_m / last_d) : scale_;
    TrackFrame frame(f.image, scale_);
    const auto a = t.t1->Update(frame), b = t.t2->Update(frame);
    update_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return {Measure(f.source_index, a, b, sMr_, w_.cam, w_.d, w_.range, drive_, &out_.frames.back()),
            int{a.found} + int{b.found}, &extractor_};
  }

  std::expected<bool, core::Error> Act(int, FeaturePair&, const NnStep& step, const FrameRecord&) {
    out_.frames.push_back(step.frame);
    const NnDriveFrame& f = out_.frames.back();
    out_.lost_frames += f.lost;
    steer_ = f.lost
                 ? 0.0
                 : servo::ProportionalSteeringRad(std::vector<Vec2>{f.p1_px, f.p2_px}, w_.cam.pinhole.cx, c_.k1, w_.k2);
    out_.frames.back().steering_rad = steer_;
    step_ = c_.speed_m_s / c_.frame_rate_hz;
    if (f.lost && c_.rbf.lost_reaction == tracker::target::LostReaction::kStop)
      return out_.end_reason = "stopped: a feature lost", false;
    if (f.lost && c_.rbf.lost_reaction == tracker::target::LostReaction::kBackUp) step_ = -step_;
    lost_run_ = f.lost ? lost_run_ + 1 : 0;
    if (lost_run_ >= c_.max_lost_frames) return out_.end_reason = "lost", false;
    if (!f.lost && f.d_star_m > 0 && f.d_star_m <= c_.goal_distance_m) return out_.end_reason = "goal", false;
    return true;
  }

  double update_ms() const { return update_ms_; }
  const Drive& drive() const { return drive_; }

 private:
  const NnDriveConfig& c_;
  const NnDriveSurface& s_;
  const std::string& extractor_;
  Start w_;
  Drive drive_;
  std::mt19937_64& rng_;
  NnDriveRecording* record_;
  NnDriveRun& out_;
  SE3 sMr_;
  double steer_ = 0.0, step_ = 0.0, scale_ = 1.0, update_ms_ = 0.0;
  int lost_run_ = 0;
};

NnDriveRun RunOne(const NnDriveConfig& c, std::size_t surface_index, int run, const std::string& extractor,
                  NnDriveRecording* record = nullptr) {
  const NnDriveSurface& s = c.surfaces[surface_index];
  NnDriveRun out;
  out.extractor = extractor, out.surface = s.name, out.run = run;
  out.seed = c.seed + 1000 * surface_index + static_cast<std::uint64_t>(run);
  std::mt19937_64 rng(out.seed);
  auto setup = Setup(c, s, run, rng);
  if (!setup) return out.end_reason = setup.error().ToString(), out;
  const sim::RoverWorld& world = setup->world;
  ForwardCamera cam(c.camera);
  const SE3 sMr0 = world.SettledPose(setup->start.x, setup->start.y, setup->start.heading);
  const cv::Mat first = cam.Frame(world, sMr0, out.seed, 0);
  const auto d = Designate(world, cam, sMr0, c);
  if (!d) return out.end_reason = "designation: a feature is not on the rock in the first frame", out;
  const double k2 = 1.0 / cam.pinhole.fx;  // the angle a pixel subtends at the centre
  auto range = tracker::target::TwoFeatureRange::Designate(d->distance_m, d->px2.x() - d->px1.x(), k2);
  auto t1 = MakeTrack(extractor, first, d->px1, c), t2 = MakeTrack(extractor, first, d->px2, c);
  if (!range || !t1 || !t2)
    return out.end_reason = "designation: " + (range ? std::string("tracker") : range.error()), out;
  if (record)
    record->px1 = d->px1, record->px2 = d->px2, record->designated_distance_m = d->distance_m, record->k2 = k2;
  Record(record, first, cam, sMr0, *d);
  const PointTrack::Result r1{true, d->px1, 0, 0}, r2{true, d->px2, 0, 0};
  out.frames.push_back(Measure(0, r1, r2, sMr0, cam, *d, *range, setup->start, nullptr));
  FeaturePair features{std::move(*t1), std::move(*t2)};
  NnDriveKind kind(c, s, extractor, {world, cam, *d, *range, k2}, setup->start, rng, record, out);
  if (auto loop = RunTrackingLoop(kind, features, c.max_frames); !loop) out.end_reason = loop.error().ToString();
  if (out.end_reason.empty()) out.end_reason = "frame limit";
  const NnDriveFrame& last = out.frames.back();
  out.neurons = last.neurons, out.final_true_distance_m = last.true_distance_m, out.final_d_star_m = last.d_star_m;
  out.reached_target =
      out.end_reason == "goal" && std::abs(last.true_distance_m - c.goal_distance_m) <= c.goal_tolerance_m;
  out.ms_per_update_mean = out.frames.size() > 1 ? kind.update_ms() / (out.frames.size() - 1) : 0.0;
  const Drive& drive = kind.drive();
  out.slip_pct_mean = drive.wheel_m > 0 ? 100.0 * (1.0 - drive.true_m / drive.wheel_m) : 0.0;
  return out;
}

}  // namespace

std::expected<NnDriveRuns, core::Error> RunNnDrive(const NnDriveConfig& config) {
  if (auto ok = config.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  NnDriveRuns out{config, {}};
  struct Task {
    std::string extractor;
    std::size_t surface;
    int run;
  };
  std::vector<Task> tasks;
  for (const auto& e : config.extractors)
    for (std::size_t s = 0; s < config.surfaces.size(); ++s)
      for (int r = 0; r < config.surfaces[s].runs; ++r) tasks.push_back({e, s, r});
  out.runs.resize(tasks.size());
  std::vector<char> ran(tasks.size(), 0);
  ExpectTasks(static_cast<std::int64_t>(tasks.size()));
  tbb::parallel_for(std::size_t{0}, tasks.size(), [&](std::size_t i) {
    if (StopRequested()) return;  // Ctrl-C: the drives done so far are the result
    out.runs[i] = RunOne(config, tasks[i].surface, tasks[i].run, tasks[i].extractor);
    out.runs[i].goal = tasks[i].extractor == config.goal_extractor;
    if (StopRequested()) return;  // cut short by the stop: not a whole drive, dropped
    ran[i] = 1;
    CountTask();
  });
  for (std::size_t i = tasks.size(); i-- > 0;)
    if (!ran[i]) out.runs.erase(out.runs.begin() + static_cast<std::ptrdiff_t>(i));
  return out;
}

std::expected<NnDriveRecording, core::Error> RecordNnDrive(const NnDriveConfig& config, std::size_t surface_index,
                                                           int run, const std::string& extractor) {
  if (auto ok = config.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  if (surface_index >= config.surfaces.size())
    return std::unexpected(
        core::Error::BadInput(fmt::format("surface {} of {}", surface_index, config.surfaces.size())));
  NnDriveRecording record;
  record.run = RunOne(config, surface_index, run, extractor, &record);
  if (record.frames.size() < 2) return std::unexpected(core::Error::Internal("recording: " + record.run.end_reason));
  return record;
}

}  // namespace homing::scenarios
