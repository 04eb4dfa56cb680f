#include "homing/scenarios/kind_run.hpp"
#include "homing/scenarios/rover_images.hpp"
#include "homing/scenarios/rover_scenario_file.hpp"

namespace homing::scenarios::kinds {

Kind RoverImagesKind() {
  Kind k{"rover_images", "the rover's trackers on recorded stereo pairs", "", {}, {}, {}, {}};
  k.required_yaml =
      "left: \"left/%04d.png\"\nright: \"right/%04d.png\"\n"
      "calibration: {left: \"left.cahvor\", right: \"right.cahvor\"}\ndesignation: {pixel: [512, 384]}\n";
  k.parse = [](const YamlFields& root) { return AsScenario("rover_images", ParseRoverImages(root)); };
  k.check_files = [](const YamlFields& root, Scenario& s) {
    return CheckStereoFiles(root, *s.As<RoverImagesConfig>());
  };
  k.run = [](const Scenario& s, const RunContext& c) {
    return Written(RunRoverImages(*s.As<RoverImagesConfig>()), c, WriteRoverImagesOutputs,
                   [](const RoverImagesRun& r) {
                     const bool met = std::all_of(r.tracks.begin(), r.tracks.end(), [](const auto& t) {
                       return t.final_state != core::TrackerState::kFailed;
                     });
                     return GoalVerdict{met, "every configuration keeps the target to the last pair"};
                   },
                   {"stops.csv", "designation.png", "final_*.png", "subframes_*.png"});
  };
  return k;
}

}  // namespace homing::scenarios::kinds
