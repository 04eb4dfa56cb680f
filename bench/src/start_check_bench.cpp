#include "homing/bench/start_check_bench.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "homing/core/atomic_file.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/core/se3.hpp"
#include "homing/scenarios/rendezvous_world.hpp"
#include "homing/tracker/model_tracker.hpp"
#include "homing/tracker/pose_search.hpp"

namespace homing::bench {
namespace {

struct ViewCounts {
  double distance_m = 0.0;  // of the first satellite (all share the path)
  int starts = 0;
  int accepted = 0;       // the start check passes at the exact true pose
  int tracked = 0;        // the first frame from the true pose is tracked and within 1 % / 2 deg
  int tracked_wrong = 0;  // ... tracked, but beyond it (the search moved it off)
  int wrong_locks = 0, rejected = 0, recovered = 0;
  // Starts 2 % / 3 deg off: acquired within 1 % / 2 deg, tracked beyond it, of them NORMAL.
  int near_starts = 0, near_acquired = 0, near_wrong = 0, near_normal_wrong = 0;
};

// A pose's error against the truth: position in % of the distance, rotation in degrees.
struct ErrorPctDeg {
  double t_pct = 0.0, r_deg = 0.0;
};
ErrorPctDeg ErrorOf(const core::SE3& est, const core::SE3& truth) {
  const core::PoseError e = core::PoseDifference(est, truth);
  return {100.0 * e.translation_m / truth.translation().norm(), e.rotation_rad / core::kDeg};
}

// A wrong pose the tracker could not move back to the truth: beyond 1 % of the distance or 2 deg.
bool Wrong(const core::SE3& est, const core::SE3& truth) {
  const ErrorPctDeg e = ErrorOf(est, truth);
  return e.t_pct > 1.0 || e.r_deg > 2.0;
}

// The campaign's random sun (unseen_satellites.yaml): lighting the approach side.
sim::LightingSchedule RandomSun(std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 11);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  sim::LightingSchedule schedule;
  sim::LightingSchedule::Entry e;
  e.lighting.ambient = 0.03;
  e.lighting.suns.push_back({core::Vec3(u(rng), u(rng), 0.9).normalized(), 1.0, true});
  schedule.entries.push_back(e);
  return schedule;
}

// scenarios/rendezvous/realistic.yaml's render lines: its lens and blur, without its
// calibration error (the check is asked about the image, not the calibration).
scenarios::ImperfectCamera RealisticLens() {
  scenarios::ImperfectCamera c;
  c.lens = {.k1 = -0.12, .k2 = 0.05, .p1 = 0.0008, .p2 = -0.0005};
  c.defocus_sigma_px = 0.7;
  c.motion_blur_px = 1.5;
  c.motion_blur_angle_deg = 30.0;
  return c;
}

// The start check of the band for the pose's distance, at that pose.
tracker::StartVerdict CheckAt(const tracker::ModelTracker& tracker, const cv::Mat& image, const core::SE3& cMo) {
  const auto& levels = tracker.config().levels;
  const double d = cMo.translation().norm();
  int level = 0;
  for (std::size_t i = 0; i < levels.size(); ++i)
    if (d >= levels[i].min_distance_m && d < levels[i].max_distance_m) level = static_cast<int>(i);
  cv::Mat gray;
  image.convertTo(gray, CV_32F);
  for (const auto& m : tracker.modalities(level))
    if (const auto* check = dynamic_cast<const tracker::StartCheck*>(m.get())) return check->CheckStart(gray, cMo);
  return {};
}

// The frame count of the nominal approach at the world's rate.
int ApproachFrames(const scenarios::ApproachPath& path, double rate_hz) {
  int k = 0;
  while (scenarios::ApproachPose(path, k / rate_hz)) ++k;
  return k;
}

// One row of samples.csv: the check's measures where it ran.
std::string SampleRow(const char* start, std::uint64_t seed, int view, double distance_m, bool tracked,
                      const core::SE3& est, const core::SE3& truth, double fit_px, double explained,
                      bool uncertain = false) {
  const ErrorPctDeg e = ErrorOf(est, truth);
  return fmt::format("{},{},{},{:.4f},{},{:.4f},{:.3f},{:.3f},{:.4f},{}\n", start, seed, view, distance_m,
                     tracked ? 1 : 0, e.t_pct, e.r_deg, fit_px, explained, uncertain ? 1 : 0);
}

// Starts 5-20 % and 5-30 deg off: wrong locks the first frame's search does not undo, and
// whether the check refuses them.
void CountWrongStarts(tracker::ModelTracker& tracker, const cv::Mat& image, const core::SE3& truth, std::uint64_t seed,
                      int v, int count, ViewCounts& c, std::string& samples) {
  for (int w = 0; w < count; ++w) {
    std::mt19937_64 rng(seed * 1000003 + v * 101 + w);
    const core::InitialPoseError error{.translation_pct = std::uniform_real_distribution<double>(5, 20)(rng),
                                       .rotation_deg = std::uniform_real_distribution<double>(5, 30)(rng),
                                       .seed = seed};
    tracker.Initialize(core::PerturbPose(truth, error, v * 64 + w));
    const tracker::TrackResult r = tracker.Track(image);
    samples += SampleRow("wrong", seed, v, c.distance_m, r.target_found, r.refined_cMo, truth, r.start_fit_px,
                         r.start_explained, r.uncertain);
    if (r.target_found && !Wrong(r.cMo, truth)) {
      ++c.recovered;  // the search found the truth: no wrong lock to reject
    } else {
      ++c.wrong_locks;
      c.rejected += r.target_found ? 0 : 1;
    }
  }
}

// Starts as realistic.yaml's initial error draws them: 2 % of the distance and 3 deg off.
void CountNearStarts(tracker::ModelTracker& tracker, const cv::Mat& image, const core::SE3& truth, std::uint64_t seed,
                     int v, int count, ViewCounts& c, std::string& samples) {
  for (int n = 0; n < count; ++n) {
    const core::InitialPoseError error{.translation_pct = 2.0, .rotation_deg = 3.0, .seed = seed};
    tracker.Initialize(core::PerturbPose(truth, error, 1'000'000 + v * 64 + n));
    const tracker::TrackResult r = tracker.Track(image);
    samples += SampleRow("near", seed, v, c.distance_m, r.target_found, r.refined_cMo, truth, r.start_fit_px,
                         r.start_explained, r.uncertain);
    const bool wrong = Wrong(r.cMo, truth);
    ++c.near_starts;
    c.near_acquired += r.target_found && !wrong ? 1 : 0;
    c.near_wrong += r.target_found && wrong ? 1 : 0;
    c.near_normal_wrong += r.target_found && !r.uncertain && wrong ? 1 : 0;
  }
}

std::expected<void, core::Error> CountSatellite(std::uint64_t seed, const StartCheckBenchOptions& o,
                                                std::vector<ViewCounts>& views, std::string& samples) {
  scenarios::RendezvousWorldSpec spec;
  spec.seed = seed;
  spec.target.generate_seed = seed;
  spec.target.models = scenarios::MeshDerivedBands();  // as target: {generate: {seed}} reads it
  spec.lighting = RandomSun(seed);
  if (o.realistic_lens) spec.imperfect_camera = RealisticLens();
  auto world = scenarios::RendezvousWorld::Create(spec);
  if (!world) return std::unexpected(world.error());
  tracker::ModelTrackerConfig tc;
  tc.levels = world->target().Levels("C2");
  auto tracker = tracker::ModelTracker::Create(tc, world->tracker_camera(), &world->scene());
  if (!tracker) return std::unexpected(core::Error::BadInput(tracker.error()));
  const scenarios::ApproachPath path;
  const int frames = ApproachFrames(path, spec.rate_hz);
  sim::RenderOutput out;
  for (int v = 0; v < o.views; ++v) {
    const int k = o.views == 1 ? 0 : v * (frames - 1) / (o.views - 1);
    const core::SE3 truth = scenarios::ApproachPose(path, k / spec.rate_hz)->cMo;
    world->Render(k, truth, out);
    ViewCounts& c = views[v];
    c.distance_m = truth.translation().norm();
    ++c.starts;
    tracker->Initialize(truth);  // the check as a start meets it: the modalities' state cleared
    const tracker::StartVerdict at_truth = CheckAt(*tracker, out.image, truth);
    c.accepted += at_truth.passes ? 1 : 0;
    samples +=
        SampleRow("truth", seed, v, c.distance_m, at_truth.passes, truth, truth, at_truth.score, at_truth.explained);
    tracker->Initialize(truth);
    const tracker::TrackResult a = tracker->Track(out.image);
    c.tracked += a.target_found && !Wrong(a.cMo, truth) ? 1 : 0;
    c.tracked_wrong += a.target_found && Wrong(a.cMo, truth) ? 1 : 0;
    CountWrongStarts(*tracker, out.image, truth, seed, v, o.wrong_per_view, c, samples);
    CountNearStarts(*tracker, out.image, truth, seed, v, o.near_per_view, c, samples);
  }
  return {};
}

nlohmann::json ViewRow(const ViewCounts& c, double acceptance) {
  return {{"distance_m", c.distance_m},
          {"starts", c.starts},
          {"accepted", c.accepted},
          {"acceptance", acceptance},
          {"tracked_from_truth", c.tracked},
          {"tracked_wrong_from_truth", c.tracked_wrong},
          {"wrong_locks", c.wrong_locks},
          {"rejected", c.rejected},
          {"recovered", c.recovered},
          {"near_starts", c.near_starts},
          {"near_acquired", c.near_acquired},
          {"near_tracked_wrong", c.near_wrong},
          {"near_normal_wrong", c.near_normal_wrong}};
}

}  // namespace

std::expected<std::string, core::Error> RunStartCheckBench(const std::filesystem::path& out_dir,
                                                           const StartCheckBenchOptions& o) {
  std::vector<ViewCounts> views(o.views);
  std::string samples = "start,seed,view,distance_m,tracked,err_pct,err_deg,chamfer_px,explained,uncertain\n";
  for (int i = 0; i < o.satellites; ++i)
    if (auto ok = CountSatellite(o.first_seed + i, o, views, samples); !ok) return std::unexpected(ok.error());
  if (auto ok = core::WriteFileAtomically(out_dir / "samples.csv", samples); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  nlohmann::json j, rows = nlohmann::json::array();
  ViewCounts all;
  double min_accept = 1.0;
  for (const ViewCounts& c : views) {
    const double accept = c.starts ? double(c.accepted) / c.starts : 0.0;
    min_accept = std::min(min_accept, accept);
    rows.push_back(ViewRow(c, accept));
    all.starts += c.starts, all.accepted += c.accepted, all.wrong_locks += c.wrong_locks;
    all.tracked += c.tracked, all.tracked_wrong += c.tracked_wrong;
    all.rejected += c.rejected, all.recovered += c.recovered;
    all.near_starts += c.near_starts, all.near_acquired += c.near_acquired, all.near_wrong += c.near_wrong;
    all.near_normal_wrong += c.near_normal_wrong;
  }
  j["first_seed"] = o.first_seed;
  j["satellites"] = o.satellites;
  j["camera"] = o.realistic_lens ? "realistic lens and blur" : "nominal";
  j["split"] = o.first_seed >= 1000 ? "test" : (o.first_seed + o.satellites <= 1000 ? "tuning" : "both");
  j["views"] = rows;
  j["acceptance"] = all.starts ? double(all.accepted) / all.starts : 0.0;
  j["acceptance_min_over_distances"] = min_accept;
  j["rejection"] = all.wrong_locks ? double(all.rejected) / all.wrong_locks : 1.0;
  j["wrong_locks"] = all.wrong_locks;
  j["tracked_from_truth"] = all.starts ? double(all.tracked) / all.starts : 0.0;
  j["tracked_wrong_from_truth"] = all.tracked_wrong;
  j["recovered_from_wrong_starts"] = all.recovered;
  j["acquired_from_near_starts"] = all.near_starts ? double(all.near_acquired) / all.near_starts : 0.0;
  j["tracked_wrong_from_near_starts"] = all.near_wrong;
  j["normal_wrong_from_near_starts"] = all.near_normal_wrong;
  j["targets"] = {{"acceptance_min_over_distances", ">= 0.99"}, {"rejection", ">= 0.99"}};
  j["met"] = min_accept >= 0.99 && j["rejection"].get<double>() >= 0.99;
  j["note"] =
      "accepted: the start check passes at the exact true pose; tracked_from_truth: the first frame "
      "from the true pose is tracked (health and start check on the pose that frame's search reached) "
      "within 1 % / 2 deg; wrong lock: a start 5-20 % and 5-30 deg off still beyond 1 % / 2 deg after that "
      "frame's search, rejected when the frame is not tracked; near start: 2 % / 3 deg off, acquired when the "
      "first frame is tracked within 1 % / 2 deg, normal_wrong when tracked NORMAL beyond it";
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  return text;
}

}  // namespace homing::bench
