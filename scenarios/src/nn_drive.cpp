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
  Drive drive = setup->start;
  const SE3 sMr0 = world.SettledPose(drive.x, drive.y, drive.heading);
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
  out.frames.push_back(Measure(0, r1, r2, sMr0, cam, *d, *range, drive, nullptr));
  double steer = servo::ProportionalSteeringRad(std::vector<Vec2>{d->px1, d->px2}, cam.pinhole.cx, c.k1, k2);
  out.frames.back().steering_rad = steer;
  double update_ms = 0.0, step = c.speed_m_s / c.frame_rate_hz, scale = 1.0;
  int lost_run = 0;
  for (int k = 1; k <= c.max_frames; ++k) {
    Move(drive, steer, step, world.params().body.wheelbase_m, rng, s, c);
    const SE3 sMr = world.SettledPose(drive.x, drive.y, drive.heading);
    const cv::Mat img = cam.Frame(world, sMr, out.seed, k);
    Record(record, img, cam, sMr, *d);
    const auto t0 = std::chrono::steady_clock::now();
    // The target's growth since the designation, from the last D* (vision only).
    const double last_d = out.frames.back().d_star_m > 0 ? out.frames.back().d_star_m : 0.0;
    scale = last_d > 0 ? std::max(1.0, d->distance_m / last_d) : scale;
    TrackFrame frame(img, scale);
    const auto a = (*t1)->Update(frame), b = (*t2)->Update(frame);
    update_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.frames.push_back(Measure(k, a, b, sMr, cam, *d, *range, drive, &out.frames.back()));
    const NnDriveFrame& f = out.frames.back();
    out.lost_frames += f.lost;
    steer = f.lost ? 0.0 : servo::ProportionalSteeringRad(std::vector<Vec2>{a.px, b.px}, cam.pinhole.cx, c.k1, k2);
    out.frames.back().steering_rad = steer;
    step = c.speed_m_s / c.frame_rate_hz;
    if (f.lost && c.rbf.lost_reaction == tracker::target::LostReaction::kStop) {
      out.end_reason = "stopped: a feature lost";
      break;
    }
    if (f.lost && c.rbf.lost_reaction == tracker::target::LostReaction::kBackUp) step = -step;
    lost_run = f.lost ? lost_run + 1 : 0;
    if (lost_run >= c.max_lost_frames) {
      out.end_reason = "lost";
      break;
    }
    if (!f.lost && f.d_star_m > 0 && f.d_star_m <= c.goal_distance_m) {
      out.end_reason = "goal";
      break;
    }
  }
  if (out.end_reason.empty()) out.end_reason = "frame limit";
  const NnDriveFrame& last = out.frames.back();
  out.neurons = last.neurons, out.final_true_distance_m = last.true_distance_m, out.final_d_star_m = last.d_star_m;
  out.reached_target =
      out.end_reason == "goal" && std::abs(last.true_distance_m - c.goal_distance_m) <= c.goal_tolerance_m;
  out.ms_per_update_mean = out.frames.size() > 1 ? update_ms / (out.frames.size() - 1) : 0.0;
  out.slip_pct_mean = drive.wheel_m > 0 ? 100.0 * (1.0 - drive.true_m / drive.wheel_m) : 0.0;
  return out;
}

}  // namespace

const core::OptionTable<NnDriveConfig>& NnDriveFields() {
  static const core::OptionTable<NnDriveConfig> table = [] {
    core::OptionTable<NnDriveConfig> t;
    t.Real("frame_rate_hz", &NnDriveConfig::frame_rate_hz, 0.1, 100.0, "Hz", "the camera's frame rate");
    t.Real("speed_m_s", &NnDriveConfig::speed_m_s, 0.001, 5.0, "m/s", "the rover's speed");
    t.Real("k1", &NnDriveConfig::k1, 0.0, 100.0, "", "the steering gain (seed 003 k1)");
    t.Real("max_steering_deg", &NnDriveConfig::max_steering_deg, 1.0, 60.0, "deg", "the steering angle limit");
    t.Real("start_distance_m", &NnDriveConfig::start_distance_m, 0.5, 100.0, "m", "camera to the features' centroid");
    t.Real("start_bearing_deg", &NnDriveConfig::start_bearing_deg, 0.0, 30.0, "deg",
           "each run starts with the rock up to this off its heading");
    t.Real("goal_distance_m", &NnDriveConfig::goal_distance_m, 0.2, 100.0, "m", "the drive ends when D* reaches it");
    t.Real("goal_tolerance_m", &NnDriveConfig::goal_tolerance_m, 0.0, 10.0, "m",
           "reached: the true distance within this of the goal");
    t.Real("heading_sigma_deg", &NnDriveConfig::heading_sigma_deg, 0.0, 10.0, "deg",
           "per frame, the steering's execution error");
    t.Integer("max_frames", &NnDriveConfig::max_frames, 1, 100000, "frames", "a drive's frames at most");
    t.Integer("max_lost_frames", &NnDriveConfig::max_lost_frames, 1, 100000, "frames",
              "lost this many frames in a row: the drive ends");
    t.Real("feature_half_separation_m", &NnDriveConfig::feature_half_separation_m, 0.01, 10.0, "m",
           "the two features: this left and right of the rock's centre");
    return t;
  }();
  return table;
}

namespace {

core::InputError FieldError(std::string field, std::string message) {
  return core::InputError{{}, 0, 0, std::move(field), std::move(message)};
}

std::expected<void, core::InputError> ValidateCameraAndSurfaces(const NnDriveConfig& c) {
  const auto& k = c.camera;
  if (k.width_px < 64 || k.height_px < 48 || k.width_px > 4096 || k.height_px > 4096 || !(k.hfov_deg >= 5.0) ||
      !(k.hfov_deg <= 120.0) || !(k.height_m > 0.05 && k.height_m < 5.0) || !(std::abs(k.tilt_deg) <= 60.0))
    return std::unexpected(
        FieldError("camera", "size 64x48..4096 px, hfov_deg in [5, 120], height_m in (0.05, 5), tilt_deg within 60"));
  if (c.surfaces.empty() || c.surfaces.size() > 20) return std::unexpected(FieldError("surfaces", "1..20 needed"));
  for (std::size_t i = 0; i < c.surfaces.size(); ++i) {
    const auto& s = c.surfaces[i];
    if (s.runs < 1 || s.runs > 200 || !(s.slip_mean >= 0.0 && s.slip_mean < 1.0) ||
        !(s.slip_sigma >= 0.0 && s.slip_sigma <= 1.0) || !(s.slope_deg >= 0.0 && s.slope_deg <= 30.0))
      return std::unexpected(FieldError(fmt::format("surfaces[{}]", i),
                                        fmt::format("{}: runs 1..200, slip_mean in [0, 1), slip_sigma in [0, 1], "
                                                    "slope_deg in [0, 30]",
                                                    s.name)));
  }
  return {};
}

}  // namespace

std::expected<void, core::InputError> NnDriveConfig::Validate() const {
  if (auto ok = world.Validate(); !ok) return std::unexpected(FieldError("world", ok.error()));
  if (target_rock < 0 || target_rock >= static_cast<int>(world.rocks.size()))
    return std::unexpected(FieldError("target_rock", fmt::format("must index world.rocks (got {})", target_rock)));
  if (auto ok = ValidateCameraAndSurfaces(*this); !ok) return ok;
  if (extractors.empty()) return std::unexpected(FieldError("extractors", "at least one"));
  for (const auto& e : extractors)
    if (e != "NCC" && !tracker::target::ParseProfileExtractor(e))
      return std::unexpected(
          FieldError("extractors", fmt::format("unknown '{}' (HV, HVMean, HVMeanGradient, NCC)", e)));
  if (std::find(extractors.begin(), extractors.end(), goal_extractor) == extractors.end())
    return std::unexpected(FieldError("goal_extractor", fmt::format("'{}' is not one of the extractors: name the one "
                                                                    "the goal judges",
                                                                    goal_extractor)));
  if (auto ok = rbf.Validate(); !ok) return std::unexpected(FieldError("rbf", ok.error()));
  if (ncc_template_px < 5 || ncc_template_px > 101 || ncc_template_px % 2 == 0)
    return std::unexpected(FieldError("ncc.template_px", "must be odd, in 5..101"));
  if (!(ncc_min_score > -1.0 && ncc_min_score < 1.0))
    return std::unexpected(FieldError("ncc.min_score", "must be in (-1, 1)"));
  if (auto ok = NnDriveFields().CheckValues(*this, "drive."); !ok) return ok;
  if (!(wrong_px >= kMinWrongPx && wrong_px <= kMaxWrongPx))
    return std::unexpected(
        FieldError("wrong_px", fmt::format("must be in [{}, {}] px (got {})", kMinWrongPx, kMaxWrongPx, wrong_px)));
  if (!(goal_distance_m < start_distance_m))
    return std::unexpected(
        FieldError("drive.goal_distance_m", fmt::format("must be under start_distance_m (got {})", goal_distance_m)));
  return {};
}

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
