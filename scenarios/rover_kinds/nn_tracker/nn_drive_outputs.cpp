// The continuous drive's summary (seed 003 Table 1's shape) and logs.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/nn_drive.hpp"

namespace homing::scenarios {
namespace {

// How well an indicator flags the frames where a feature is wrong (truth: farther than
// wrong_px from its true projection): recall over the wrong frames, precision over the
// flagged ones.
struct FlagScore {
  int wrong = 0, flagged = 0, both = 0;
  nlohmann::json Json() const {
    return {{"wrong_frames", wrong},
            {"flagged_frames", flagged},
            {"flagged_and_wrong", both},
            {"recall", wrong > 0 ? double(both) / wrong : 0.0},
            {"precision", flagged > 0 ? double(both) / flagged : 0.0}};
  }
};

template <typename Flag>
FlagScore Score(const NnDriveRuns& c, const std::string& extractor, Flag flag) {
  FlagScore s;
  for (const auto& r : c.runs) {
    if (r.extractor != extractor) continue;
    for (std::size_t k = 1; k < r.frames.size(); ++k) {
      const auto& f = r.frames[k];
      const bool wrong = std::max(f.error1_px, f.error2_px) > c.config.wrong_px, flagged = flag(f);
      s.wrong += wrong, s.flagged += flagged, s.both += wrong && flagged;
    }
  }
  return s;
}

nlohmann::json ExtractorTable(const NnDriveRuns& c) {
  nlohmann::json table = nlohmann::json::array();
  for (const auto& e : c.config.extractors) {
    int runs = 0, reached = 0, lost = 0, frames = 0, neurons = 0;
    for (const auto& r : c.runs)
      if (r.extractor == e)
        ++runs, reached += r.reached_target, lost += r.lost_frames, frames += r.frames.size(), neurons += r.neurons;
    const int strong = c.config.rbf.strong_hits;
    table.push_back(
        {{"name", e},
         {"runs", runs},
         {"reached_target", reached},
         {"frames", frames},
         {"lost", lost},
         {"neurons", neurons},
         // A confident response (strong hits on both features, or NCC's score) while wrong.
         {"confident_and_wrong_frames",
          Score(c, e,
                [&](const NnDriveFrame& f) { return e == "NCC" ? !f.lost : std::min(f.hits1, f.hits2) >= strong; })
              .both},
         {"hits_flag_loss", Score(c, e, [&](const NnDriveFrame& f) { return f.lost; }).Json()},
         {"dy_slope_flags_loss",
          Score(c, e, [&](const NnDriveFrame& f) { return std::abs(f.dy_slope_px) > 2.0; }).Json()}});
  }
  return table;
}

nlohmann::json SlipJson(const NnDriveRuns& c) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : c.config.surfaces) {
    double wheel = 0, vision = 0, truth = 0;
    int n = 0;
    for (const auto& r : c.runs) {
      if (r.surface != s.name || r.frames.empty()) continue;
      const auto& f = r.frames.back();
      wheel += f.wheel_distance_m, vision += f.vision_distance_m, truth += f.true_travelled_m, ++n;
    }
    if (n == 0) continue;
    out.push_back({{"surface", s.name},
                   {"slip_mean", s.slip_mean},
                   {"wheel_distance_m_mean", wheel / n},
                   {"vision_distance_m_mean", vision / n},
                   {"true_distance_m_mean", truth / n}});
  }
  return out;
}

}  // namespace

std::string NnDriveSummaryJson(const NnDriveRuns& result) {
  const auto& c = result.config;
  nlohmann::json j;
  j["kind"] = "nn_tracker";
  j["name"] = c.name;
  j["seed"] = c.seed;
  j["frame_rate_hz"] = c.frame_rate_hz, j["speed_m_s"] = c.speed_m_s;
  j["start_distance_m"] = c.start_distance_m, j["goal_distance_m"] = c.goal_distance_m;
  j["note"] =
      "lost: frames with either feature not found (RBF: hits under weak_hits; NCC: score under ncc_min_score); "
      "wrong: a feature farther than wrong_px from its true projection (scoring only); the designation's distance "
      "and the accelerometer's roll are simulated from the truth";
  j["extractors"] = nlohmann::json::array();
  for (const auto& r : result.runs) {
    j["extractors"].push_back({{"name", r.extractor},
                               {"surface", r.surface},
                               {"run", r.run},
                               {"frames", r.frames.size()},
                               {"lost", r.lost_frames},
                               {"neurons", r.neurons},
                               {"reached_target", r.reached_target},
                               {"end", r.end_reason},
                               {"final_distance_m", r.final_true_distance_m},
                               {"final_d_star_m", r.final_d_star_m},
                               {"slip_pct", r.slip_pct_mean},
                               {"ms_per_update", r.ms_per_update_mean}});
  }
  j["table"] = ExtractorTable(result);
  j["slip"] = SlipJson(result);
  return j.dump(2) + "\n";
}

std::expected<void, std::string> WriteNnDriveOutputs(const NnDriveRuns& result, const std::filesystem::path& out_dir) {
  std::string runs =
      "extractor,surface,run,seed,frames,lost,neurons,reached_target,end,final_distance_m,"
      "final_d_star_m,slip_pct,ms_per_update\n";
  std::string frames =
      "extractor,surface,run,frame,x1_px,y1_px,x2_px,y2_px,hits1,hits2,lost,dx_px,dy_px,dy_slope_px,"
      "roll_residual_px,roll_deg,d_star_m,steering_rad,wheel_distance_m,vision_distance_m,true_distance_m,"
      "true_travelled_m,error1_px,error2_px,neurons\n";
  for (const auto& r : result.runs) {
    runs += fmt::format("{},{},{},{},{},{},{},{},\"{}\",{:.3f},{:.3f},{:.2f},{:.3f}\n", r.extractor, r.surface, r.run,
                        r.seed, r.frames.size(), r.lost_frames, r.neurons, r.reached_target ? 1 : 0, r.end_reason,
                        r.final_true_distance_m, r.final_d_star_m, r.slip_pct_mean, r.ms_per_update_mean);
    for (const auto& f : r.frames) {
      frames += fmt::format(
          "{},{},{},{},{:.2f},{:.2f},{:.2f},{:.2f},{},{},{},{:.2f},{:.2f},{:.2f},{:.2f},{:.3f},{:.3f},{:.4f},{:.3f},"
          "{:.3f},{:.3f},{:.3f},{:.2f},{:.2f},{}\n",
          r.extractor, r.surface, r.run, f.frame, f.p1_px.x(), f.p1_px.y(), f.p2_px.x(), f.p2_px.y(), f.hits1, f.hits2,
          f.lost ? 1 : 0, f.dx_px, f.dy_px, f.dy_slope_px, f.roll_residual_px, f.roll_deg, f.d_star_m, f.steering_rad,
          f.wheel_distance_m, f.vision_distance_m, f.true_distance_m, f.true_travelled_m, std::min(f.error1_px, 1e6),
          std::min(f.error2_px, 1e6), f.neurons);
    }
  }
  for (const auto& [name, text] :
       {std::pair{"summary.json", NnDriveSummaryJson(result)}, {"runs.csv", runs}, {"frames.csv", frames}}) {
    if (auto ok = core::WriteFileAtomically(out_dir / name, text); !ok) return std::unexpected(ok.error());
  }
  return {};
}

}  // namespace homing::scenarios
