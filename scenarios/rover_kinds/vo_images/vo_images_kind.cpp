#include "homing/scenarios/kind_run.hpp"
#include "homing/scenarios/rover_scenario_file.hpp"
#include "homing/scenarios/vo_images.hpp"

namespace homing::scenarios::kinds {

Kind VoImagesKind() {
  Kind k{"vo_images", "stereo visual odometry on recorded pairs", "", {}, {}, {}, {}};
  k.required_yaml =
      "left: \"left/%04d.png\"\nright: \"right/%04d.png\"\n"
      "calibration: {left: \"left.cahvor\", right: \"right.cahvor\"}\n";
  k.parse = [](const YamlFields& root) { return AsScenario("vo_images", ParseVoImages(root)); };
  k.check_files = [](const YamlFields& root, Scenario& s) { return CheckStereoFiles(root, *s.As<VoImagesConfig>()); };
  k.run = [](const Scenario& s, const RunContext& c) {
    const VoImagesConfig& config = *s.As<VoImagesConfig>();
    std::vector<std::string> files{"trajectory.csv", "trajectory.tum"};
    if (!config.odometry.empty()) files.push_back("odometry.tum");
    // A failed step falls back to the prediction and is reported, not fatal.
    return Written(
        RunVoImages(config), c, WriteVoImagesOutputs,
        [](const VoImagesRun&) {
          return GoalVerdict{true, "none: a failed step is reported in the trajectory"};
        },
        files);
  };
  return k;
}

}  // namespace homing::scenarios::kinds
