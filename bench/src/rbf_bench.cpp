#include "homing/bench/rbf_bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <vector>

#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/nn_drive.hpp"
#include "homing/tracker/target/rbf_tracker.hpp"
#include "homing/tracker/target/two_feature_range.hpp"

namespace homing::bench {
namespace {

using core::Vec2;
namespace tt = tracker::target;

// The drives: the nn_tracker scenario's scene (scenarios/rover/nn_tracker.yaml), run 0 of
// each surface, steered by HVMean.
scenarios::NnDriveConfig DriveConfig() {
  scenarios::NnDriveConfig c;
  c.seed = 3;
  c.world.terrain.size_m = 30.0;
  sim::RockPlacement rock;
  rock.rock.radii_m = core::Vec3(0.45, 0.65, 0.42);
  rock.rock.bumpiness = 0.15, rock.rock.seed = 3;
  c.world.rocks = {rock};
  c.extractors = {"HVMean"};
  return c;
}

// A recorded drive and its frames as 3-channel copies (KCF's colour-names features need
// them: on one-channel frames with its default parameters TrackerKCF 4.6 throws at the
// second update, opencv/opencv#22203), made once outside every timed scope.
struct BenchDrive {
  scenarios::NnDriveRecording rec;
  std::vector<cv::Mat> bgr;
};

// One replay of a recording by one tracker: per update (two per frame, feature 1 then 2)
// its time, where it put the feature and whether it found it.
struct Replay {
  std::vector<double> ms;
  std::vector<Vec2> px;
  std::vector<bool> found;
  std::string error;  // the peer threw (the updates from there on count as lost)
};

// A tracker as the replay drives it: start on frame 0 at both designations, then one
// update per feature per frame.
struct Side {
  std::string name;
  std::function<Replay(const BenchDrive&)> replay;
};

template <typename F>
double TimedMs(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// homing: both features through the RBF tracker, the frame reduced by D0 / D* from the
// last frame's pair (vision only, as in the drive). One update: one feature's Update on
// the frame, its reduction and prefix sums included.
Replay ReplayRbf(const scenarios::NnDriveRecording& rec, tt::ProfileExtractor extractor) {
  tt::RbfTrackerParams p = DriveConfig().rbf;
  p.extractor = extractor;
  auto t1 = tt::RbfTracker::Start(rec.frames[0], rec.px1, p), t2 = tt::RbfTracker::Start(rec.frames[0], rec.px2, p);
  const auto range = tt::TwoFeatureRange::Designate(rec.designated_distance_m, rec.px2.x() - rec.px1.x(), rec.k2);
  Replay out;
  if (!t1 || !t2 || !range) return out;
  double scale = 1.0;
  for (std::size_t k = 1; k < rec.frames.size(); ++k) {
    tt::RbfUpdate a, b;
    out.ms.push_back(TimedMs([&] { a = t1->Update(rec.frames[k], scale); }));
    out.ms.push_back(TimedMs([&] { b = t2->Update(rec.frames[k], scale); }));
    out.px.push_back(a.center_px), out.px.push_back(b.center_px);
    out.found.push_back(a.found), out.found.push_back(b.found);
    if (a.found && b.found)
      if (const auto d = range->SmallAngleDistanceM(b.center_px.x() - a.center_px.x()); d && *d > 0)
        scale = std::max(1.0, rec.designated_distance_m / *d);
  }
  return out;
}

struct KcfSetting {
  int box_px = 16;
  bool grey = false;  // GRAY features on the one-channel frames (else the defaults' CN + GRAY on BGR copies)
  cv::TrackerKCF::Params params;
  nlohmann::json Json() const {
    return {{"box_px", box_px},
            {"frames", grey ? "grey" : "bgr"},
            {"compressed_size", params.compressed_size},
            {"interp_factor", params.interp_factor},
            {"desc_pca", params.desc_pca},
            {"desc_npca", params.desc_npca},
            {"compress_feature", params.compress_feature}};
  }
};

// KCF: a box_px square about each designation; the feature is the box's centre plus the
// designation's offset from it (the box sits on whole pixels).
Replay ReplayKcf(const BenchDrive& drive, const KcfSetting& s) {
  const scenarios::NnDriveRecording& rec = drive.rec;
  const std::vector<cv::Mat>& frames = s.grey ? rec.frames : drive.bgr;
  Replay out;
  std::vector<cv::Ptr<cv::TrackerKCF>> kcf;
  std::vector<Vec2> offset, last;
  std::size_t k = 1;
  try {
    for (const Vec2& px : {rec.px1, rec.px2}) {
      const double half = 0.5 * (s.box_px - 1);
      const cv::Rect box(static_cast<int>(std::lround(px.x() - half)), static_cast<int>(std::lround(px.y() - half)),
                         s.box_px, s.box_px);
      kcf.push_back(cv::TrackerKCF::create(s.params));
      kcf.back()->init(frames[0], box);
      offset.push_back(px - Vec2(box.x + half, box.y + half)), last.push_back(px);
    }
    for (; k < rec.frames.size(); ++k)
      for (int f = 0; f < 2; ++f) {
        cv::Rect box;
        bool ok = false;
        out.ms.push_back(TimedMs([&] { ok = kcf[f]->update(frames[k], box); }));
        const double half = 0.5 * (box.width - 1);
        if (ok) last[f] = Vec2(box.x + half, box.y + half) + offset[f];
        out.px.push_back(last[f]), out.found.push_back(ok);
      }
  } catch (const cv::Exception& e) {
    out.error = fmt::format("frame {}: {}", k, e.what());
    out.ms.resize(out.px.size());
    last.resize(2, rec.px1);
    while (out.px.size() < 2 * (rec.frames.size() - 1))
      out.px.push_back(last[out.px.size() % 2]), out.found.push_back(false);
  }
  return out;
}

std::vector<KcfSetting> KcfSweep() {
  std::vector<KcfSetting> sweep;
  for (int box : {16, 24, 32, 48, 64})
    for (float interp : {0.02f, 0.075f, 0.2f, 0.35f, 0.5f})
      for (bool grey_only : {false, true}) {
        KcfSetting s;
        s.box_px = box, s.params.interp_factor = interp;
        if (grey_only)  // the one grey setting that runs (opencv_contrib#3893)
          s.grey = true, s.params.desc_pca = s.params.desc_npca = cv::TrackerKCF::GRAY, s.params.compressed_size = 1;
        sweep.push_back(s);
      }
  return sweep;
}

// A side's accuracy against the truth and its time per update (the least over the replays).
struct ReplayScore {
  double ms_mean = 0, ms_median = 0, ms_p95 = 0, error_px_mean = 0, error_px_max = 0;
  int updates = 0, wrong = 0, lost = 0, first_wrong_frame = -1;
  std::string error;
  nlohmann::json Json() const {
    return {{"ms_per_update_mean", ms_mean},
            {"ms_per_update_median", ms_median},
            {"ms_per_update_p95", ms_p95},
            {"error_px_mean", error_px_mean},
            {"error_px_max", error_px_max},
            {"updates", updates},
            {"wrong_updates", wrong},
            {"lost_updates", lost},
            {"first_wrong_frame", first_wrong_frame},
            {"error", error}};
  }
};

ReplayScore ScoreReplay(const scenarios::NnDriveRecording& rec, const Replay& r, std::vector<double> ms,
                        double wrong_px) {
  ReplayScore s;
  s.updates = static_cast<int>(r.px.size()), s.error = r.error;
  int scored = 0;
  for (std::size_t i = 0; i < r.px.size(); ++i) {
    const std::size_t frame = i / 2 + 1;
    const Vec2& truth = i % 2 == 0 ? rec.true1_px[frame] : rec.true2_px[frame];
    s.lost += !r.found[i];
    if (!truth.allFinite()) continue;
    const double e = (r.px[i] - truth).norm();
    s.error_px_mean += e, s.error_px_max = std::max(s.error_px_max, e), ++scored;
    const bool wrong = e > wrong_px || !r.found[i];
    s.wrong += wrong;
    if (wrong && s.first_wrong_frame < 0) s.first_wrong_frame = static_cast<int>(frame);
  }
  s.error_px_mean /= std::max(scored, 1);
  if (!ms.empty()) {
    for (double m : ms) s.ms_mean += m;
    s.ms_mean /= ms.size();
    std::sort(ms.begin(), ms.end());
    s.ms_median = ms[ms.size() / 2], s.ms_p95 = ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
  }
  return s;
}

// Every side replayed `repeats` times, the sides alternating; each update's time is its
// least over the replays (the same frames give the same states and results).
std::vector<ReplayScore> RunSides(const BenchDrive& drive, const std::vector<Side>& sides, int repeats,
                                  double wrong_px) {
  std::vector<Replay> first(sides.size());
  std::vector<std::vector<double>> least(sides.size());
  for (int r = 0; r < repeats; ++r)
    for (std::size_t s = 0; s < sides.size(); ++s) {
      Replay replay = sides[s].replay(drive);
      if (r == 0) first[s] = replay, least[s] = replay.ms;
      for (std::size_t i = 0; i < least[s].size() && i < replay.ms.size(); ++i)
        least[s][i] = std::min(least[s][i], replay.ms[i]);
    }
  std::vector<ReplayScore> out;
  for (std::size_t s = 0; s < sides.size(); ++s) out.push_back(ScoreReplay(drive.rec, first[s], least[s], wrong_px));
  return out;
}

// Better: fewer wrong updates, then the smaller mean error.
bool Better(const ReplayScore& a, const ReplayScore& b) {
  return a.wrong != b.wrong ? a.wrong < b.wrong : a.error_px_mean < b.error_px_mean;
}

}  // namespace

namespace {

std::vector<Side> Sides(const KcfSetting& kcf_default, const KcfSetting& kcf_tuned) {
  std::vector<Side> sides;
  for (tt::ProfileExtractor e :
       {tt::ProfileExtractor::kHV, tt::ProfileExtractor::kHVMean, tt::ProfileExtractor::kHVMeanGradient})
    sides.push_back({std::string(tt::ToString(e)), [e](const BenchDrive& d) { return ReplayRbf(d.rec, e); }});
  sides.push_back({"kcf_default", [kcf_default](const BenchDrive& d) { return ReplayKcf(d, kcf_default); }});
  sides.push_back({"kcf_tuned", [kcf_tuned](const BenchDrive& d) { return ReplayKcf(d, kcf_tuned); }});
  return sides;
}

// The sweep scored on both drives together (one setting for all), untimed.
std::pair<KcfSetting, nlohmann::json> TuneKcf(const std::vector<BenchDrive>& drives, double wrong_px) {
  const auto sweep = KcfSweep();
  nlohmann::json rows = nlohmann::json::array();
  std::size_t best = 0;
  ReplayScore best_score;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    ReplayScore total;
    for (const auto& d : drives) {
      const ReplayScore s = ScoreReplay(d.rec, ReplayKcf(d, sweep[i]), {}, wrong_px);
      total.wrong += s.wrong, total.error_px_mean += s.error_px_mean / drives.size();
      if (!s.error.empty()) total.error = s.error;
    }
    rows.push_back({{"settings", sweep[i].Json()},
                    {"wrong_updates", total.wrong},
                    {"error_px_mean", total.error_px_mean},
                    {"error", total.error}});
    if (i == 0 || Better(total, best_score)) best = i, best_score = total;
  }
  return {sweep[best], rows};
}

}  // namespace

std::expected<std::string, core::Error> RunRbfBench(const std::filesystem::path& out_dir, const RbfBenchOptions& o) {
  cv::setNumThreads(1);  // one core for every side
  const scenarios::NnDriveConfig config = DriveConfig();
  std::vector<BenchDrive> drives;
  for (std::size_t s = 0; s < config.surfaces.size(); ++s) {
    auto rec = scenarios::RecordNnDrive(config, s, 0, "HVMean");
    if (!rec) return std::unexpected(rec.error());
    BenchDrive d{std::move(*rec), {}};
    for (const cv::Mat& f : d.rec.frames) cv::cvtColor(f, d.bgr.emplace_back(), cv::COLOR_GRAY2BGR);
    drives.push_back(std::move(d));
  }
  KcfSetting kcf_default;  // the API's defaults, a box the size of homing's region of interest
  kcf_default.box_px = config.rbf.roi_width_px;
  const auto [kcf_tuned, sweep] = TuneKcf(drives, o.wrong_px);
  nlohmann::json j;
  j["bench"] = "rbf";
  j["peer"] = "OpenCV contrib TrackerKCF (4.6)";
  j["note"] =
      "the same recorded 320x240 frames (CV_8U) for every side, one core; one update: one feature's update on one "
      "frame (homing: the frame's reduction by D0 / D* and its prefix sums included; KCF: its own feature "
      "extraction), the least of `repeats` replays, the sides alternating; errors against the true projections; "
      "wrong: over wrong_px or lost; kcf_default: TrackerKCF::Params() with a box the size of homing's region of "
      "interest, on BGR copies of the frames (made outside the timed scope; on one-channel frames its defaults "
      "throw at the second update, opencv/opencv#22203); kcf_tuned: the sweep's fewest wrong updates then least mean "
      "error over both drives; KCF has no "
      "scale input and sees the full frames; speed_ratio: kcf_tuned / HVMean median ms";
  j["repeats"] = o.repeats, j["wrong_px"] = o.wrong_px, j["kcf_sweep"] = sweep;
  j["kcf_default_settings"] = kcf_default.Json(), j["kcf_tuned_settings"] = kcf_tuned.Json();
  j["target_ms"] = 2.0;
  j["drives"] = nlohmann::json::array();
  const auto sides = Sides(kcf_default, kcf_tuned);
  for (const auto& drive : drives) {
    const scenarios::NnDriveRecording& rec = drive.rec;
    const auto scores = RunSides(drive, sides, o.repeats, o.wrong_px);
    nlohmann::json row{{"surface", rec.run.surface}, {"frames", rec.frames.size()}, {"end", rec.run.end_reason}};
    for (std::size_t s = 0; s < sides.size(); ++s) row[sides[s].name] = scores[s].Json();
    const ReplayScore& ours = scores[1];
    row["speed_ratio"] = scores[4].ms_median / std::max(ours.ms_median, 1e-9);
    row["speed_ratio_default"] = scores[3].ms_median / std::max(ours.ms_median, 1e-9);
    row["hvmean_under_target"] = ours.ms_p95 < 2.0;
    j["drives"].push_back(row);
  }
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error(), out_dir / "bench.json"));
  return text;
}

}  // namespace homing::bench
