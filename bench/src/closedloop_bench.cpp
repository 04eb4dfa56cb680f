#include "homing/bench/closedloop_bench.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/closed_loop.hpp"

namespace homing::bench {

std::expected<std::string, core::Error> RunClosedLoopBench(const std::filesystem::path& out_dir, double seconds) {
  scenarios::ClosedLoopConfig c;  // the built-in default: strong light, 2 1/2 D
  c.max_time_s = seconds;
  const auto t0 = std::chrono::steady_clock::now();
  auto run = scenarios::RunClosedLoop(c);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!run) return std::unexpected(run.error());
  double loop_ms = 0.0;
  for (const auto& f : run->frames) loop_ms += f.loop_ms;
  const double fps = run->frames.size() / wall;
  nlohmann::json j;
  j["frames"] = run->frames.size();
  j["wall_s"] = wall;
  j["frames_per_s"] = fps;
  j["loop_ms_per_frame"] = loop_ms / run->frames.size();  // render + track + servo + arm
  j["target_frames_per_s"] = 30.0;
  j["ratio_to_target"] = fps / 30.0;
  j["real_time_ratio"] = fps / c.rate_hz;
  j["note"] = "the default closed-loop run's first seconds, all stages, on this machine's cores";
  const std::string text = j.dump(2) + "\n";
  if (auto ok = core::WriteFileAtomically(out_dir / "bench.json", text); !ok)
    return std::unexpected(core::Error::Io(ok.error()));
  return text;
}

}  // namespace homing::bench
