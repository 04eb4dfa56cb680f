#include <fmt/format.h>
#include "homing/scenarios/rover_drive.hpp"
#include "homing/scenarios/rover_scenario_file.hpp"

#include "homing/scenarios/kind_run.hpp"

namespace homing::scenarios::kinds {

Kind RoverDriveKind() {
  Kind k{"rover_drive", "driving to a designated rock, stop by stop (seed 001 Table I)", "", {}, {}, {}, {}};
  k.parse = [](const YamlFields& root) { return AsScenario("rover_drive", ParseRoverDrive(root)); };
  k.run = [](const Scenario& s, const RunContext& c) {
    return Written(
        RunRoverDrive(*s.As<RoverDriveConfig>()), c, WriteRoverDriveOutputs,
        [](const RoverDriveRuns& r) {
          const auto none =
              std::find_if(r.table.begin(), r.table.end(), [](const auto& row) { return row.dead_reckoning; });
          const bool met = std::all_of(r.table.begin(), r.table.end(), [&](const auto& row) {
            return !row.goal || (row.runs == r.config.runs && row.tracked == row.runs &&
                                 row.error_cm_3sigma < none->error_cm_3sigma);
          });
          return GoalVerdict{met, fmt::format("every run of {} reaches the goal tracked and beats dead reckoning "
                                              "(seed 001 Table I)",
                                              r.config.base.goal_tracker)};
        },
        {"runs.csv", "stops.csv", "designation.png", "final_*.png", "subframes_*.png"});
  };
  return k;
}

}  // namespace homing::scenarios::kinds
