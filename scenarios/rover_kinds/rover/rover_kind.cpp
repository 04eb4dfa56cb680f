#include <fmt/format.h>
#include "homing/scenarios/rover.hpp"
#include "homing/scenarios/rover_scenario_file.hpp"

#include "homing/scenarios/kind_run.hpp"

namespace homing::scenarios::kinds {

Kind RoverKind() {
  Kind k{"rover", "rover targeted driving: the trackers over a traverse of stops (seed 000, seed 001)", "", {}, {}, {},
         {}};
  k.parse = [](const YamlFields& root) { return AsScenario("rover", ParseRover(root)); };
  k.run = [](const Scenario& s, const RunContext& c) {
    return Written(RunRover(*s.As<RoverConfig>()), c, WriteRoverOutputs,
                   [](const RoverRun& r) {
                     const bool met = std::all_of(r.table.begin(), r.table.end(), [](const auto& row) {
                       return !row.goal || row.tracked - row.boundary_tracked == row.targets - row.boundary_targets;
                     });
                     return GoalVerdict{
                         met, fmt::format("{} keeps every target not picked on an occluding boundary, at every step",
                                          r.config.goal_tracker)};
                   },
                   {"targets.csv", "frames.csv"});
  };
  return k;
}

}  // namespace homing::scenarios::kinds
