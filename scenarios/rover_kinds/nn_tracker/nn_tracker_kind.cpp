#include <fmt/format.h>
#include "homing/scenarios/nn_drive.hpp"
#include "homing/scenarios/nn_drive_file.hpp"

#include "homing/scenarios/kind_run.hpp"

namespace homing::scenarios::kinds {

Kind NnTrackerKind() {
  Kind k{"nn_tracker", "the neural-network tracker driving to a rock (seed 003)", "", {}, {}, {}, {}};
  k.parse = [](const YamlFields& root) { return AsScenario("nn_tracker", ParseNnDrive(root)); };
  k.run = [](const Scenario& s, const RunContext& c) {
    return Written(RunNnDrive(*s.As<NnDriveConfig>()), c, WriteNnDriveOutputs,
                   [](const NnDriveRuns& r) {
                     const bool met = std::all_of(r.runs.begin(), r.runs.end(), [](const auto& run) {
                       return run.extractor != "HVMean" || run.reached_target;
                     });
                     return GoalVerdict{met, "every run of the seed's best extractor (HVMean) reaches the rock"};
                   },
                   {"runs.csv", "frames.csv"});
  };
  return k;
}

}  // namespace homing::scenarios::kinds
