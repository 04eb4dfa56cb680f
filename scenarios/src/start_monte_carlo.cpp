#include "homing/scenarios/start_monte_carlo.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "run_summary.hpp"

namespace homing::scenarios {

bool WithinNominalAccuracy(const FrameRecord& f) {
  if (!f.tracked || !f.cMo_true) return false;
  if (!(std::abs(f.err_pct[0]) < kNominalLateralPct && std::abs(f.err_pct[1]) < kNominalLateralPct &&
        std::abs(f.err_pct[2]) < kNominalRangePct))
    return false;
  return std::abs(f.err_deg[0]) < kNominalRotationDeg && std::abs(f.err_deg[1]) < kNominalRotationDeg &&
         std::abs(f.err_deg[2]) < kNominalRotationDeg;
}

namespace {

// The stored frames replayed through the one frame loop, from a perturbed first pose.
class ReplayKind {
 public:
  ReplayKind(const std::vector<AcquiredFrame>& frames, const core::SE3& start) : frames_(frames), start_(start) {}

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::edge::EdgeTracker& tracker) {
    if (k >= static_cast<int>(frames_.size())) return std::nullopt;
    if (k == 0) tracker.Initialize(start_);
    return frames_[k];
  }
  std::expected<bool, core::Error> Act(int, const tracker::edge::EdgeTracker&, const tracker::edge::EdgeTrackResult&,
                                       const FrameRecord&) {
    return true;
  }

 private:
  const std::vector<AcquiredFrame>& frames_;
  core::SE3 start_;
};

StartOutcome Score(int draw, const std::vector<FrameRecord>& records, int within) {
  StartOutcome o;
  o.draw = draw;
  int k = static_cast<int>(records.size());
  while (k > 0 && WithinNominalAccuracy(records[k - 1])) --k;
  o.frames_to_converge = k < static_cast<int>(records.size()) ? k : -1;
  o.converged = o.frames_to_converge >= 0 && o.frames_to_converge < within;
  if (!records.empty()) {
    o.first_frame_ms = records.front().track_ms;
    o.last = records.back();
  }
  return o;
}

}  // namespace

std::expected<StartMonteCarlo, core::Error> RunStartMonteCarlo(const StartMonteCarloConfig& config,
                                                               const std::vector<AcquiredFrame>& frames,
                                                               const tracker::edge::EdgeTrackerConfig& tracker_config,
                                                               const core::Camera& camera,
                                                               const models::RayScene* scene) {
  if (config.starts < 1) return std::unexpected(core::Error::BadInput("monte_carlo_starts must be >= 1"));
  if (frames.empty() || !frames.front().cMo_true)
    return std::unexpected(core::Error::BadInput("the start Monte Carlo needs frames with ground truth"));
  StartMonteCarlo mc{config, static_cast<int>(frames.size()), std::vector<StartOutcome>(config.starts)};
  std::vector<std::optional<core::Error>> errors(config.starts);
  tbb::parallel_for(0, config.starts, [&](int i) {
    auto tracker = tracker::edge::EdgeTracker::Create(tracker_config, camera, scene);
    if (!tracker) {
      errors[i] = core::Error::BadInput(tracker.error());
      return;
    }
    ReplayKind kind(frames, core::PerturbPose(*frames.front().cMo_true, config.error, static_cast<std::uint64_t>(i)));
    auto records = RunTrackingLoop(kind, *tracker);
    if (!records) {
      errors[i] = records.error();
      return;
    }
    mc.starts[i] = Score(i, *records, config.converge_within_frames);
  });
  for (const auto& e : errors)
    if (e) return std::unexpected(*e);
  return mc;
}

nlohmann::json StartMonteCarloJson(const StartMonteCarlo& mc) {
  int converged = 0;
  std::vector<double> frames_to_converge, first_ms;
  for (const StartOutcome& s : mc.starts) {
    converged += s.converged ? 1 : 0;
    if (s.frames_to_converge >= 0) frames_to_converge.push_back(s.frames_to_converge);
    first_ms.push_back(s.first_frame_ms);
  }
  nlohmann::json j;
  j["translation_pct"] = mc.config.error.translation_pct;
  j["rotation_deg"] = mc.config.error.rotation_deg;
  j["seed"] = mc.config.error.seed;
  j["starts"] = mc.config.starts;
  j["frames"] = mc.frames;
  j["converge_within_frames"] = mc.config.converge_within_frames;
  j["converged"] = converged;
  j["converged_pct"] = 100.0 * converged / std::max(1, mc.config.starts);
  j["frames_to_converge"] = StatsJson(frames_to_converge, false);
  j["first_frame_ms"] = StatsJson(first_ms, false);
  j["accuracy"] = {{"x_pct", kNominalLateralPct},
                   {"y_pct", kNominalLateralPct},
                   {"z_pct", kNominalRangePct},
                   {"rot_deg", kNominalRotationDeg}};
  return j;
}

std::string StartsCsv(const StartMonteCarlo& mc) {
  std::string out =
      "draw,converged,frames_to_converge,first_frame_ms,last_tracked,last_state,"
      "err_x_pct,err_y_pct,err_z_pct,err_rx_deg,err_ry_deg,err_rz_deg\n";
  for (const StartOutcome& s : mc.starts) {
    const FrameRecord& f = s.last;
    out += fmt::format("{},{},{},{:.3f},{},{},{:.5f},{:.5f},{:.5f},{:.4f},{:.4f},{:.4f}\n", s.draw, s.converged ? 1 : 0,
                       s.frames_to_converge, s.first_frame_ms, f.tracked ? 1 : 0, f.state, f.err_pct[0], f.err_pct[1],
                       f.err_pct[2], f.err_deg[0], f.err_deg[1], f.err_deg[2]);
  }
  return out;
}

}  // namespace homing::scenarios
