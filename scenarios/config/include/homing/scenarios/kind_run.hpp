#pragma once
// What every kind's run does after its job: the outputs written atomically, then the goal
// rule checked on the result. Used by every kind's entry.
#include <algorithm>
#include <expected>
#include <string>
#include <vector>

#include "homing/scenarios/kind.hpp"

namespace homing::scenarios::kinds {

template <typename Run, typename Write, typename Goal>
std::expected<KindOutcome, core::Error> Written(const std::expected<Run, core::Error>& run, const RunContext& context,
                                                Write write, Goal goal, std::vector<std::string> files) {
  if (!run) return std::unexpected(run.error());
  if (auto ok = write(*run, context.out_dir); !ok) return std::unexpected(core::Error::Io(ok.error()));
  return KindOutcome{goal(*run), std::move(files)};
}

// The overlay video's path where the run writes one.
inline std::filesystem::path VideoPath(const RunContext& context) {
  return context.video ? context.out_dir / "overlay.mp4" : std::filesystem::path();
}

template <typename Run>
bool AllTracked(const Run& run) {
  return std::all_of(run.frames.begin(), run.frames.end(), [](const auto& f) { return f.tracked; });
}

// A kind's parse result as a Scenario of that kind.
template <typename Config>
std::expected<Scenario, core::InputError> AsScenario(const std::string& kind,
                                                     std::expected<Config, core::InputError> config) {
  if (!config) return std::unexpected(config.error());
  return Scenario(kind, std::move(*config));
}

}  // namespace homing::scenarios::kinds
