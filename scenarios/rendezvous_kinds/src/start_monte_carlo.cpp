#include "homing/scenarios/start_monte_carlo.hpp"
#include "homing/scenarios/run_progress.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "homing/scenarios/run_summary.hpp"

namespace homing::scenarios {

bool WithinNominalAccuracy(const FrameRecord& f) {
  if (!f.tracked || !f.truth) return false;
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
  // acquisition: set, `start` is a coarse prior acquired from on the first frame.
  ReplayKind(const std::vector<AcquiredFrame>& frames, const core::SE3& start,
             const tracker::edge::AcquisitionParams* acquisition, StartOutcome& outcome)
      : frames_(frames), start_(start), acquisition_(acquisition), outcome_(outcome) {}

  std::expected<std::optional<AcquiredFrame>, core::Error> Acquire(int k, tracker::ModelTracker& tracker) {
    if (k >= static_cast<int>(frames_.size())) return std::nullopt;
    if (k == 0 && acquisition_ == nullptr) tracker.Initialize(start_);
    if (k == 0 && acquisition_ != nullptr) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto a = tracker::edge::Acquire(tracker, frames_[0].image, start_, *acquisition_);
      outcome_.acquire_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      outcome_.self_acquired = a.acquired;
      outcome_.hypotheses = a.hypotheses;
    }
    return frames_[k];
  }
  std::expected<bool, core::Error> Act(int, const tracker::ModelTracker&, const tracker::TrackResult&,
                                       const FrameRecord&) {
    return true;
  }

 private:
  const std::vector<AcquiredFrame>& frames_;
  core::SE3 start_;
  const tracker::edge::AcquisitionParams* acquisition_;
  StartOutcome& outcome_;
};

void Score(int draw, const std::vector<FrameRecord>& records, int within, StartOutcome& o) {
  o.draw = draw;
  int k = static_cast<int>(records.size());
  while (k > 0 && WithinNominalAccuracy(records[k - 1])) --k;
  o.frames_to_converge = k < static_cast<int>(records.size()) ? k : -1;
  o.converged = o.frames_to_converge >= 0 && o.frames_to_converge < within;
  if (!records.empty()) {
    o.first_frame_ms = records.front().track_ms;
    o.last = records.back();
  }
}

}  // namespace

std::expected<StartMonteCarlo, core::Error> RunStartMonteCarlo(const StartMonteCarloConfig& config,
                                                               const std::vector<AcquiredFrame>& frames,
                                                               const tracker::ModelTrackerConfig& tracker_config,
                                                               const core::Camera& camera,
                                                               const models::RayScene* scene) {
  if (config.starts < 1) return std::unexpected(core::Error::BadInput("monte_carlo_starts must be >= 1"));
  if (frames.empty() || !frames.front().truth)
    return std::unexpected(core::Error::BadInput("the start Monte Carlo needs frames with ground truth"));
  StartMonteCarlo mc{config, static_cast<int>(frames.size()), std::vector<StartOutcome>(config.starts)};
  std::vector<std::optional<core::Error>> errors(config.starts);
  const bool counting = CurrentProgress().tasks_total == 0;
  if (counting) ExpectTasks(config.starts);
  tbb::parallel_for(0, config.starts, [&](int i) {
    if (StopRequested()) return;  // Ctrl-C: a start not run stays unconverged; the run says interrupted
    auto tracker = tracker::ModelTracker::Create(tracker_config, camera, scene);
    if (!tracker) {
      errors[i] = core::Error::BadInput(tracker.error());
      return;
    }
    const core::SE3& truth = frames.front().truth->pose;
    const auto draw = static_cast<std::uint64_t>(i);
    const core::SE3 start = config.coarse_prior ? core::DrawCoarsePrior(truth, camera, *config.coarse_prior, draw)
                                                : core::PerturbPose(truth, config.error, draw);
    ReplayKind kind(frames, start, config.coarse_prior ? &config.acquisition : nullptr, mc.starts[i]);
    auto records = RunTrackingLoop(kind, *tracker);
    if (StopRequested()) return;  // cut short by the stop: scored as not run
    if (!records) {
      errors[i] = records.error();
      return;
    }
    Score(i, *records, config.converge_within_frames, mc.starts[i]);
    if (counting) CountTask();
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
  if (mc.config.coarse_prior) {
    std::vector<double> acquire_ms;
    int self_acquired = 0;
    for (const StartOutcome& s : mc.starts) acquire_ms.push_back(s.acquire_ms), self_acquired += s.self_acquired;
    j["coarse_prior"] = {{"range_pct", mc.config.coarse_prior->range_pct},
                         {"attitude_deg", mc.config.coarse_prior->attitude_deg},
                         {"anywhere_in_image", mc.config.coarse_prior->anywhere_in_image},
                         {"seed", mc.config.coarse_prior->seed}};
    j["acquire_ms"] = StatsJson(acquire_ms, false);
    j["acquire_ms_max"] = acquire_ms.empty() ? 0.0 : *std::max_element(acquire_ms.begin(), acquire_ms.end());
    j["self_reported_acquired"] = self_acquired;
    j["hypotheses_per_start"] = mc.starts.empty() ? 0 : mc.starts.front().hypotheses;
  }
  j["accuracy"] = {{"x_pct", kNominalLateralPct},
                   {"y_pct", kNominalLateralPct},
                   {"z_pct", kNominalRangePct},
                   {"rot_deg", kNominalRotationDeg}};
  return j;
}

std::string StartsCsv(const StartMonteCarlo& mc) {
  std::string out =
      "draw,converged,frames_to_converge,first_frame_ms,acquire_ms,self_acquired,last_tracked,last_state,"
      "err_x_pct,err_y_pct,err_z_pct,err_rx_deg,err_ry_deg,err_rz_deg\n";
  for (const StartOutcome& s : mc.starts) {
    const FrameRecord& f = s.last;
    out += fmt::format("{},{},{},{:.3f},{:.3f},{},{},{},{:.5f},{:.5f},{:.5f},{:.4f},{:.4f},{:.4f}\n", s.draw,
                       s.converged ? 1 : 0, s.frames_to_converge, s.first_frame_ms, s.acquire_ms,
                       s.self_acquired ? 1 : 0, f.tracked ? 1 : 0, ToString(f.state), f.err_pct[0], f.err_pct[1],
                       f.err_pct[2], f.err_deg[0], f.err_deg[1], f.err_deg[2]);
  }
  return out;
}

}  // namespace homing::scenarios
