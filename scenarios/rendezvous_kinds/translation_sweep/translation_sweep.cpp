#include "homing/scenarios/translation_sweep.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "homing/core/atomic_file.hpp"
#include "homing/core/look_at.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/types.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/scenarios/open_loop.hpp"
#include "homing/scenarios/run_progress.hpp"
#include "homing/scenarios/tracking_loop.hpp"
#include "homing/tracker/model_tracker.hpp"

namespace homing::scenarios {
namespace {

struct TableIiEntry {
  const char* configuration;
  double distance_m, x_px, y_px;
};
// Seed 004 Table II: target motion limits (px/frame).
constexpr TableIiEntry kTableIi[] = {
    {"C1", 0.3, 5.5, 3.8}, {"C1", 0.5, 6.0, 5.4}, {"C1", 0.9, 6.6, 5.8}, {"C1", 1.3, 6.8, 6.0},
    {"C2", 0.3, 8.1, 7.9}, {"C2", 0.5, 6.0, 5.9}, {"C2", 0.9, 5.8, 5.8}, {"C2", 1.3, 5.4, 6.0},
};

tracker::ModelTrackerConfig TrackerFor(const std::string& configuration, const Target& target,
                                       const TranslationSweepConfig& c) {
  tracker::ModelTrackerConfig tc;
  tc.levels = target.Levels(configuration);
  tc.constant_velocity = c.constant_velocity;
  tc.pyramid_levels = c.pyramid_levels;
  c.health.ApplyTo(tc);
  return tc;
}

// The camera's local scale along the axis at the image centre (1 where it does not project).
double FocalPx(const core::Camera& camera, const std::string& axis) {
  const double f = CentralFocalPx(camera, axis == "x" ? 0 : 1);
  return f > 0 ? f : 1.0;
}

// One trial as a kind of the one frame loop: render the scripted pose, score the
// estimate, stop at the first frame not followed.
template <typename PoseAt>
struct TrialKind {
  const RendezvousWorld& world;
  SweepTrial& trial;
  double distance_m;
  int moving_frames;
  PoseAt pose_at;
  sim::RenderOutput buffers;

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::ModelTracker&) {
    if (k > moving_frames) return std::nullopt;
    const core::SE3 truth = pose_at(k);
    world.Render(k, truth, buffers);
    return AcquiredFrame{buffers.image, 0.0, -1, "", Truth::Pose(truth), std::nullopt};
  }
  std::expected<bool, core::Error> Act(int k, tracker::ModelTracker&, const tracker::TrackResult& r,
                                       const FrameRecord& f) {
    const core::SE3& truth = f.truth->pose;
    const double err_pct = 100.0 * (r.cMo.translation() - truth.translation()).norm() / distance_m;
    const double err_deg = core::LogSO3(r.cMo.rotation() * truth.rotation().transpose()).norm() / core::kDeg;
    trial.frames = k + 1;
    trial.max_err_pct = std::max(trial.max_err_pct, std::isfinite(err_pct) ? err_pct : 1e9);
    trial.max_err_deg = std::max(trial.max_err_deg, std::isfinite(err_deg) ? err_deg : 1e9);
    if (!r.target_found || !(err_pct < 1.0) || !(err_deg < 5.0)) {
      trial.followed = false;
      trial.first_failure = k;
      return false;
    }
    return true;
  }
};

SweepTrial RunTrial(const RendezvousWorld& world, const TranslationSweepConfig& c, const std::string& configuration,
                    double d, const std::string& axis, double speed_px) {
  SweepTrial trial{configuration, axis, d, speed_px};
  const core::Camera& cam = world.camera();
  const double f = FocalPx(cam, axis);
  // On the docking axis, looking at the mock-up centre, orientation aligned with it.
  const core::SE3 cMo0 = core::LookAt(core::Vec3(0, 0, d), core::Vec3::Zero(), core::Vec3(0, 1, 0)).Inverse();
  const core::Vec3 dir = axis == "x" ? core::Vec3::UnitX() : core::Vec3::UnitY();
  const double m_per_px = d / f;
  const int moving_frames = std::max(1, static_cast<int>(std::ceil(c.travel_px / speed_px)));
  auto pose_at = [&](int k) {  // the target starts travel/2 to one side and crosses the centre
    const double offset_px = 0.5 * c.travel_px - speed_px * k;
    return core::SE3(cMo0.rotation(), cMo0.translation() + offset_px * m_per_px * dir);
  };
  auto tracker = tracker::ModelTracker::Create(TrackerFor(configuration, world.target(), c), cam, &world.scene());
  if (!tracker) return trial;
  tracker->Initialize(core::PerturbPose(pose_at(0), c.initial_error, 0));  // every trial the same draw
  trial.followed = true;
  TrialKind kind{world, trial, d, moving_frames, pose_at, {}};
  (void)RunTrackingLoop(kind, *tracker);  // the kind never fails: it renders and scores
  return trial;
}

}  // namespace

std::expected<void, core::InputError> TranslationSweepConfig::Validate() const {
  if (auto ok = initial_error.Validate(); !ok) return std::unexpected(core::Within("initial_error", ok.error()));
  if (configurations.empty() || distances_m.empty() || axes.empty())
    return std::unexpected(core::FieldError(configurations.empty() ? "configurations"
                                            : distances_m.empty()  ? "distances_m"
                                                                   : "axes",
                                            "must not be empty"));
  for (const auto& cfg : configurations)
    if (cfg != "C1" && cfg != "C2")
      return std::unexpected(core::FieldError("configurations", fmt::format("'{}' is not C1 or C2", cfg)));
  for (const auto& a : axes)
    if (a != "x" && a != "y") return std::unexpected(core::FieldError("axes", fmt::format("'{}' is not x or y", a)));
  for (double d : distances_m)
    if (!(d > 0.12 && d < 5.0))
      return std::unexpected(core::FieldError("distances_m", fmt::format("{} is outside (0.12, 5) m", d)));
  if (!(rate_hz > 0)) return std::unexpected(core::FieldError("rate_hz", "must be positive"));
  if (!(travel_px > 0 && travel_px < 640)) return std::unexpected(core::FieldError("travel_px", "must be in (0, 640)"));
  if (!(resolution_px >= 1e-3 && max_speed_px > 1.0 && max_speed_px <= 1e4)) {  // bounded bisection
    return std::unexpected(core::FieldError("resolution_px", "must be >= 0.001 and max_speed_px in (1, 10000]"));
  }
  if (pyramid_levels < 0 || pyramid_levels > 4)
    return std::unexpected(core::FieldError("pyramid_levels", "must be 0..4"));
  if (supersampling < 1 || supersampling > 8) return std::unexpected(core::FieldError("supersampling", "must be 1..8"));
  return {};
}

double SeedTableIiLimit(const std::string& configuration, double distance_m, const std::string& axis) {
  for (const auto& e : kTableIi) {
    if (configuration == e.configuration && std::abs(distance_m - e.distance_m) < 1e-6) {
      return axis == "x" ? e.x_px : e.y_px;
    }
  }
  return 0.0;
}

std::expected<TranslationSweepRun, core::Error> RunTranslationSweep(const TranslationSweepConfig& c) {
  if (auto ok = c.Validate(); !ok) return std::unexpected(core::Error::BadInput(ok.error()));
  OpenLoopConfig render;
  render.seed = c.seed;
  render.rate_hz = c.rate_hz;
  render.supersampling = c.supersampling;
  render.read_noise_electrons = c.read_noise_electrons;
  render.shot_noise = c.shot_noise;
  render.target = c.target;
  auto world = MakeOpenLoopWorld(render);
  if (!world) return std::unexpected(world.error());
  TranslationSweepRun run{c, {}, {}};
  const models::SpaceScaling scaling;
  ExpectTasks(static_cast<std::int64_t>(c.configurations.size() * c.distances_m.size() * c.axes.size()));
  for (const auto& configuration : c.configurations) {
    for (double d : c.distances_m) {
      for (const auto& axis : c.axes) {
        if (StopRequested()) return run;  // Ctrl-C: the limits found so far
        const std::size_t first_trial = run.trials.size();

        // Double until a trial fails, then bisect between the last followed and the failed speed.
        double good = 0.0, bad = 0.0;
        for (double s = 1.0; s <= c.max_speed_px; s *= 2.0) {
          const SweepTrial t = RunTrial(*world, c, configuration, d, axis, s);
          run.trials.push_back(t);
          if (!t.followed) {
            bad = s;
            break;
          }
          good = s;
        }
        if (bad > 0.0) {
          while (bad - good > c.resolution_px) {
            const double s = 0.5 * (good + bad);
            const SweepTrial t = RunTrial(*world, c, configuration, d, axis, s);
            run.trials.push_back(t);
            (t.followed ? good : bad) = s;
          }
        }
        if (StopRequested()) {  // cut short by the stop: this limit's search is dropped, trials and all
          run.trials.resize(first_trial);
          return run;
        }
        SweepLimit l{configuration, axis, d, good, SeedTableIiLimit(configuration, d, axis)};
        const double f = FocalPx(world->camera(), axis);
        l.real_cm_frame = 100.0 * good / f * scaling.ToSpaceDistance(d);
        run.limits.push_back(l);
        CountTask();
      }
    }
  }
  return run;
}

std::string TranslationSweepSummaryJson(const TranslationSweepRun& run) {
  nlohmann::json j;
  j["kind"] = "translation_sweep";
  j["name"] = run.config.name;
  j["tracker"] = {{"constant_velocity", run.config.constant_velocity}, {"pyramid_levels", run.config.pyramid_levels}};
  j["trials"] = run.trials.size();
  bool all_2x = true;
  double worst_ratio = 1e9;
  for (const auto& l : run.limits) {
    nlohmann::json e = {{"configuration", l.configuration},
                        {"distance_m", l.distance_m},
                        {"axis", l.axis},
                        {"limit_px_per_frame", l.limit_px},
                        {"real_cm_per_frame", l.real_cm_frame}};
    if (l.seed_px > 0) {
      e["seed_px_per_frame"] = l.seed_px;
      e["ratio_to_seed"] = l.limit_px / l.seed_px;
      all_2x = all_2x && l.limit_px >= 2.0 * l.seed_px;
      worst_ratio = std::min(worst_ratio, l.limit_px / l.seed_px);
    }
    j["limits"].push_back(e);
  }
  j["all_at_least_2x_seed"] = all_2x;
  if (worst_ratio < 1e9) j["worst_ratio_to_seed"] = worst_ratio;
  j["note"] =
      "limit: largest constant image speed (from rest) with every frame tracked within 1 % of the distance and "
      "5 deg (seed 004's own rotation bound); seed: seed 004 Table II";
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteTranslationSweepOutputs(const TranslationSweepRun& run,
                                                              const std::filesystem::path& out_dir) {
  std::string csv =
      "configuration,distance_m,axis,speed_px_per_frame,frames,followed,first_failure,max_err_pct,"
      "max_err_deg\n";
  for (const auto& t : run.trials) {
    csv += fmt::format("{},{:.3f},{},{:.4f},{},{},{},{:.5f},{:.4f}\n", t.configuration, t.distance_m, t.axis,
                       t.speed_px, t.frames, t.followed ? 1 : 0, t.first_failure, t.max_err_pct, t.max_err_deg);
  }
  if (auto ok = core::WriteFileAtomically(out_dir / "trials.csv", csv); !ok) return ok;
  return core::WriteFileAtomically(out_dir / "summary.json", TranslationSweepSummaryJson(run));
}

}  // namespace homing::scenarios
