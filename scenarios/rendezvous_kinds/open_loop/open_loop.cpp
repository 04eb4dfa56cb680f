#include "homing/scenarios/open_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_io.hpp"
#include "homing/core/look_at.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/scenarios/overlay.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/run_summary.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/tracker/edge/illumination_monitor.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::scenarios {

std::expected<void, core::InputError> OpenLoopConfig::Validate() const {
  if (auto ok = RendezvousWorldSpec::Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = ApproachPath::Validate(); !ok) return std::unexpected(ok.error());
  if (configuration != "C1" && configuration != "C2") {
    return std::unexpected(
        core::FieldError("configuration", fmt::format("must be C1 or C2 (got '{}')", configuration)));
  }
  if (auto ok = initial_error.Validate(); !ok) return std::unexpected(core::Within("initial_error", ok.error()));
  if (max_frames < 0)
    return std::unexpected(core::FieldError("max_frames", fmt::format("must be >= 0 (got {})", max_frames)));
  if (pyramid_levels < 0 || pyramid_levels > 4)
    return std::unexpected(
        core::FieldError("tracker.pyramid_levels", fmt::format("must be 0..4 (got {})", pyramid_levels)));
  if (monte_carlo_starts < 0 || monte_carlo_starts > 10000)
    return std::unexpected(core::FieldError("initial_error.monte_carlo_starts",
                                            fmt::format("must be 0..10000 (got {})", monte_carlo_starts)));
  if (monte_carlo_starts > 0 && (max_frames < 1 || max_frames > 2000))
    return std::unexpected(
        core::FieldError("initial_error.monte_carlo_starts", "needs max_frames in 1..2000 (the frames kept)"));
  if (monte_carlo_starts > 0 && switch_models_on_light_change)
    return std::unexpected(
        core::FieldError("initial_error.monte_carlo_starts", "not with switch_models_on_light_change"));
  if (coarse_prior && monte_carlo_starts < 1)
    return std::unexpected(core::FieldError("initial_error.coarse_prior", "needs monte_carlo_starts >= 1"));
  if (coarse_prior) {
    if (auto ok = coarse_prior->Validate(); !ok)
      return std::unexpected(core::Within("initial_error.coarse_prior", ok.error()));
  }
  if (converge_within_frames < 1 || converge_within_frames > 2000)
    return std::unexpected(core::FieldError("initial_error.converge_within_frames",
                                            fmt::format("must be in [1, 2000] (got {})", converge_within_frames)));
  return {};
}

std::expected<RendezvousWorld, core::Error> MakeOpenLoopWorld(const OpenLoopConfig& c) {
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  auto world = RendezvousWorld::Create(c);
  if (!world) return std::unexpected(world.error());
  if (auto ok = CheckPathOutsideTarget(c, world->target()); !ok) return std::unexpected(ok.error());
  return world;
}

namespace {

// The open-loop kind on the one frame loop: the scripted trajectory rendered frame by
// frame; the tracked model drawn into the overlay video.
class OpenLoopKind {
 public:
  // kept (optional): every acquired frame is also stored there (the Monte Carlo replays them).
  OpenLoopKind(const OpenLoopConfig& config, const RendezvousWorld& world, std::optional<OverlayVideo> video,
               std::vector<AcquiredFrame>* kept)
      : config_(config), world_(world), video_(std::move(video)), kept_(kept) {}

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::ModelTracker& tracker) {
    const OpenLoopConfig& c = config_;
    const double t = k / c.rate_hz;
    const auto point = ApproachPose(c, t);
    if (!point) return std::nullopt;
    if (k == 0) {
      tracker.Initialize(core::PerturbPose(point->cMo, c.initial_error, 0));  // the true start, perturbed
    }
    world_.Render(k, point->cMo, buffers_);
    ApplyLightingEvent(k, tracker);
    AcquiredFrame frame{buffers_.image, t, -1, point->phase, Truth::Pose(point->cMo), std::nullopt};
    if (kept_ != nullptr)
      kept_->push_back({frame.image.clone(), t, -1, point->phase, Truth::Pose(point->cMo), std::nullopt});
    return frame;
  }

  std::expected<bool, core::Error> Act(int k, const tracker::ModelTracker& tracker, const tracker::TrackResult& r,
                                       const FrameRecord& f) {
    // The site-match cue: found on this frame's tracking, acted on from the next frame.
    pending_ = monitor_.UpdateSites(f.sites, f.found, r.level);
    if (pending_) Record(k, *pending_);
    if (!video_) return true;
    video_->Write(DrawTrackedFrame(
        buffers_.image, tracker, r.level, r.cMo,
        fmt::format("t {:.1f} s  d {:.3f} m  {}  {}  {}  err {:.3f} {:.3f} {:.3f} %  rot {:.2f} deg", f.t_s,
                    f.distance_m, f.phase, f.model, ToString(f.state), f.err_pct[0], f.err_pct[1], f.err_pct[2],
                    std::max({std::abs(f.err_deg[0]), std::abs(f.err_deg[1]), std::abs(f.err_deg[2])}))));
    return true;
  }

  std::expected<void, core::Error> Finish() { return OverlayVideo::CloseIfOpen(video_); }
  const std::vector<LightEvent>& events() const { return events_; }

 private:
  // Seed 004 IV.C.3: in low light the panels vanish and the antennas carry the tracking,
  // so the near model (index 1) is used; in good light the distance decides. The event is
  // detected from the images alone (tracker::edge::IlluminationMonitor: this frame's flux,
  // or the last frame's site matches), never from the simulator's light.
  void ApplyLightingEvent(int k, tracker::ModelTracker& tracker) {
    const OpenLoopConfig& c = config_;
    auto event = monitor_.Update(buffers_.image);
    if (event) Record(k, *event);
    if (!event) event = pending_;  // the last frame's site-match event
    pending_.reset();
    if (!event) return;
    if (!c.switch_models_on_light_change || c.configuration != "C2") return;
    if (*event == tracker::edge::LightLevel::kLow) {
      tracker.ForceLevel(1);
    } else {
      tracker.ReleaseLevel();
    }
  }

  void Record(int k, tracker::edge::LightLevel level) {
    events_.push_back({k, level == tracker::edge::LightLevel::kLow ? "low" : "good"});
  }

  const OpenLoopConfig& config_;
  const RendezvousWorld& world_;
  std::optional<OverlayVideo> video_;
  std::vector<AcquiredFrame>* kept_;
  sim::RenderOutput buffers_;
  tracker::edge::IlluminationMonitor monitor_;
  std::optional<tracker::edge::LightLevel> pending_;  // a site-match event, for the next frame
  std::vector<LightEvent> events_;
};

}  // namespace

namespace {

// The target's levels for the configuration; the scenario's tracker.modalities apply to the
// built-in mock-up's presets (a file's bands carry their own).
tracker::ModelTrackerConfig OpenLoopTrackerConfig(const OpenLoopConfig& c, const Target& target) {
  tracker::ModelTrackerConfig tc;
  tc.levels = target.Levels(c.configuration);
  for (auto& level : tc.levels) {
    if (c.target.builtin()) level.modalities = c.modalities;
  }
  tc.modality_options = c.modality_options;
  tc.constant_velocity = c.constant_velocity;
  tc.pyramid_levels = c.pyramid_levels;
  c.health.ApplyTo(tc);
  return tc;
}

}  // namespace

std::expected<OpenLoopRun, core::Error> RunOpenLoop(const OpenLoopConfig& c, const std::filesystem::path& video_path) {
  auto world = MakeOpenLoopWorld(c);
  if (!world) return std::unexpected(world.error());
  const tracker::ModelTrackerConfig tc = OpenLoopTrackerConfig(c, world->target());
  auto tracker = tracker::ModelTracker::Create(tc, world->tracker_camera(), &world->scene());
  if (!tracker) return std::unexpected(core::Error::BadInput(tracker.error()));
  std::optional<OverlayVideo> video;
  if (!video_path.empty()) {
    auto v =
        OverlayVideo::Open(video_path, c.rate_hz, cv::Size(world->camera().width_px(), world->camera().height_px()));
    if (!v) return std::unexpected(core::Error::Io(v.error()));
    video.emplace(std::move(*v));
  }
  int expected = 0;  // the trajectory's frames, for the progress line's ETA
  while ((c.max_frames <= 0 || expected < c.max_frames) && ApproachPose(c, expected / c.rate_hz)) ++expected;
  ExpectFrames(expected);
  std::vector<AcquiredFrame> kept;
  OpenLoopKind kind(c, *world, std::move(video), c.monte_carlo_starts > 0 ? &kept : nullptr);
  auto frames = RunTrackingLoop(kind, *tracker, c.max_frames);
  if (!frames) return std::unexpected(frames.error());
  if (auto ok = kind.Finish(); !ok) return std::unexpected(ok.error());
  OpenLoopRun run{c, std::move(*frames), 0, std::nullopt, kind.events()};
  run.model_switches = ModelSwitches(run.frames);
  if (c.monte_carlo_starts > 0) {
    StartMonteCarloConfig mc_config;
    mc_config.error = c.initial_error;
    mc_config.coarse_prior = c.coarse_prior;
    mc_config.starts = c.monte_carlo_starts;
    mc_config.converge_within_frames = c.converge_within_frames;
    auto mc = RunStartMonteCarlo(mc_config, kept, tc, world->tracker_camera(), &world->scene());
    if (!mc) return std::unexpected(mc.error());
    run.monte_carlo = std::move(*mc);
  }
  return run;
}

std::string OpenLoopSummaryJson(const OpenLoopRun& run) {
  nlohmann::json j = TrackingSummaryJson(run.frames);
  j["kind"] = "open_loop";
  j["name"] = run.config.name;
  j["configuration"] = run.config.configuration;
  if (!run.frames.empty()) {
    const models::SpaceScaling s;
    j["space_range_m"] = {s.ToSpaceDistance(run.frames.front().distance_m),
                          s.ToSpaceDistance(run.frames.back().distance_m)};
  }
  if (run.monte_carlo) j["initial_error_monte_carlo"] = StartMonteCarloJson(*run.monte_carlo);
  j["illumination_events"] = nlohmann::json::array();
  for (const LightEvent& e : run.light_events)
    j["illumination_events"].push_back({{"frame", e.frame}, {"level", e.level}});
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteOpenLoopOutputs(const OpenLoopRun& run, const std::filesystem::path& out_dir) {
  if (auto ok = core::WriteFileAtomically(out_dir / "frames.csv", FramesCsv(run.frames)); !ok) return ok;
  if (run.monte_carlo) {
    if (auto ok = core::WriteFileAtomically(out_dir / "starts.csv", StartsCsv(*run.monte_carlo)); !ok) return ok;
  }
  return core::WriteFileAtomically(out_dir / "summary.json", OpenLoopSummaryJson(run));
}

}  // namespace homing::scenarios
