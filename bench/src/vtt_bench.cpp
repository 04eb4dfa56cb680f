#include "homing/bench/vtt_bench.hpp"

#include "median_time.hpp"
#include "navcam_scene.hpp"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "homing/core/atomic_file.hpp"
#include "homing/core/camera_conversion.hpp"
#include "homing/core/look_at.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/rover_world.hpp"
#include "homing/tracker/target/visual_target_tracker.hpp"

namespace homing::bench {
namespace {

struct Pair {
  tracker::target::StereoStop stop;
};

// A navcam pair looking at the rock from `range_m` (left camera), 20 cm baseline.
std::expected<Pair, core::Error> RenderPair(const sim::RoverWorld& world, const sim::Renderer& renderer,
                                            const core::PinholeCamera& cam, double range_m) {
  const core::Vec3 rock = world.RockCentre(0);
  const core::Vec3 eye(rock.x() - range_m, rock.y() + 0.1, 1.5);
  const core::SE3 sMl = core::LookAt(eye, rock, core::Vec3(0, 0, 1));
  const core::SE3 sMr = sMl * core::SE3(core::Mat3::Identity(), core::Vec3(0.2, 0, 0));
  Pair p;
  sim::SensorModel sensor;
  sensor.electrons_per_radiance = 80000.0;
  cv::Mat img[2];
  int side = 0;
  for (const core::SE3& sMc : {sMl, sMr}) {
    sensor.frame_index = side;
    renderer.Render(world.scene(), sMc, world.lighting(), sensor).image.convertTo(img[side++], CV_32F, 1.0 / 255.0);
  }
  auto l = core::PinholeToCahvor(cam, sMl), r = core::PinholeToCahvor(cam, sMr);
  if (!l || !r) return std::unexpected(core::Error::Internal("camera models"));
  p.stop = {img[0], img[1], {*l}, {*r}};
  return p;
}

// Sums over the targets of one bench run.
struct VttTotals {
  double update_ms = 0, ncc_ms = 0, ncc_gradient_ms = 0, peer_ms = 0;
  int same = 0, measured = 0;
  double worst_gap = 0.0;  // the peer's best score minus homing's, worst over the targets
};

nlohmann::json VttJson(const VttTotals& sum) {
  nlohmann::json j;
  j["bench"] = "vtt";
  j["image"] = "1024x768 navcam pair of the rendered rock at 6 m, then 5.4 m (a 10 % step)";
  j["targets"] = sum.measured;
  j["update_ms"] = sum.update_ms / sum.measured;
  j["ncc_ms"] = sum.ncc_ms / sum.measured;
  j["ncc_with_gradient_subpixel_ms"] = sum.ncc_gradient_ms / sum.measured;
  j["peer"] = "cv::matchTemplate TM_CCOEFF_NORMED over the full 161x161 window, one thread";
  j["peer_ms"] = sum.peer_ms / sum.measured;
  j["speed_ratio"] = sum.peer_ms / sum.ncc_ms;
  j["same_peak"] = sum.same == sum.measured;
  j["same_peak_count"] = sum.same;
  j["worst_score_gap"] = sum.worst_gap;
  return j;
}

}  // namespace

std::expected<std::string, core::Error> RunVttBench(const std::filesystem::path& out_dir, const VttBenchOptions& o) {
  auto world = NavcamBenchWorld();
  if (!world) return std::unexpected(world.error());
  const core::PinholeCamera cam = NavcamBenchCamera();
  const sim::Renderer renderer(core::Camera(cam), {.supersampling = 2});
  auto a = RenderPair(*world, renderer, cam, 6.0), b = RenderPair(*world, renderer, cam, 5.4);
  if (!a || !b) return std::unexpected(a ? b.error() : a.error());
  cv::setNumThreads(1);  // one core for both
  VttTotals sum;
  const tracker::target::VisualTargetTrackerParams params;
  for (int t = 0; t < o.targets; ++t) {  // a grid of template positions on the rock
    const core::Vec2 px(512.0 + 12.0 * (t % 4 - 2), 384.0 + 10.0 * (t / 4 - 1));  // whole pixels: the same window
    auto tracker = tracker::target::VisualTargetTracker::Designate(a->stop, px, params);
    if (!tracker) continue;
    sum.update_ms += MedianMs(o.repetitions, [&] {
      auto copy = *tracker;  // each run from the same state
      (void)copy.Update(b->stop);
    });
    const cv::Mat templ = tracker::target::WarpTemplate(a->stop.left, px, 1.0, 0.0, params.template_px);
    // The same scope as the peer: the peak search (its 3x3 biquadratic fit costs nothing);
    // the gradient subpixel fit the tracker adds is timed on its own.
    tracker::target::NccMatch ours;
    tracker::target::NccParams search = params.ncc;
    search.subpixel = tracker::target::NccParams::Subpixel::kBiquadratic;
    sum.ncc_ms += MedianMs(o.repetitions, [&] { ours = *tracker::target::MatchNcc(b->stop.left, templ, px, search); });
    sum.ncc_gradient_ms +=
        MedianMs(o.repetitions, [&] { (void)tracker::target::MatchNcc(b->stop.left, templ, px, params.ncc); });
    // The peer: the whole 161x161 window, exhaustively.
    const int half = params.ncc.search_px / 2;
    const cv::Rect window(int(px.x()) - half, int(px.y()) - half, params.ncc.search_px, params.ncc.search_px);
    cv::Mat score;
    sum.peer_ms +=
        MedianMs(o.repetitions, [&] { cv::matchTemplate(b->stop.left(window), templ, score, cv::TM_CCOEFF_NORMED); });
    cv::Point best;
    double peer_score = 0.0;
    cv::minMaxLoc(score, nullptr, &peer_score, nullptr, &best);
    sum.worst_gap = std::max(sum.worst_gap, peer_score - ours.score);
    const core::Vec2 peer(window.x + best.x + params.template_px / 2, window.y + best.y + params.template_px / 2);
    sum.same += (ours.integer_px - peer).norm() < 1e-9;  // the same integer maximum
    ++sum.measured;
  }
  cv::setNumThreads(-1);
  if (sum.measured == 0) return std::unexpected(core::Error::Internal("no target could be designated"));
  const nlohmann::json j = VttJson(sum);
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  return text;
}

}  // namespace homing::bench
