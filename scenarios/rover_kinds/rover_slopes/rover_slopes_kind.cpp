#include <fmt/format.h>
#include "homing/scenarios/rover_scenario_file.hpp"
#include "homing/scenarios/rover_slopes.hpp"

#include "homing/scenarios/kind_run.hpp"

namespace homing::scenarios::kinds {

Kind RoverSlopesKind() {
  Kind k{"rover_slopes",
         "the rover's trackers on slopes with slip, trial by trial",
         "terrains: [{terrain: \"flat\"}]\n",
         {},
         {},
         {},
         {}};
  k.parse = [](const YamlFields& root) { return AsScenario("rover_slopes", ParseRoverSlopes(root)); };
  k.run = [](const Scenario& s, const RunContext& c) {
    return Written(RunRoverSlopes(*s.As<RoverSlopesConfig>()), c, WriteRoverSlopesOutputs,
                   [](const RoverSlopesRun& r) {
                     const bool met = std::all_of(r.table.begin(), r.table.end(), [](const auto& row) {
                       return row.tracker != "flown" || row.failures == 0;
                     });
                     return GoalVerdict{met, "the flown tracker fails no trial"};
                   },
                   {"trials.csv"});
  };
  return k;
}

}  // namespace homing::scenarios::kinds
