#pragma once
// Scenario files: YAML with a `kind` that selects the job. The built-in default is
// what `homing run` does without a file.
#include <expected>
#include <filesystem>
#include <variant>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/closed_loop.hpp"
#include "homing/scenarios/nn_drive.hpp"
#include "homing/scenarios/open_loop.hpp"
#include "homing/scenarios/point_approach.hpp"
#include "homing/scenarios/rover_campaign.hpp"
#include "homing/scenarios/rover_drive.hpp"
#include "homing/scenarios/rover_images.hpp"
#include "homing/scenarios/rover_slopes.hpp"
#include "homing/scenarios/sequence.hpp"
#include "homing/scenarios/translation_sweep.hpp"
#include "homing/scenarios/vo_images.hpp"

namespace homing::scenarios {

using Scenario = std::variant<PointApproachConfig, OpenLoopConfig, TranslationSweepConfig, SequenceConfig,
                              ClosedLoopConfig, RoverCampaignConfig, RoverSlopesConfig, RoverDriveConfig,
                              RoverImagesConfig, VoImagesConfig, NnDriveConfig>;

// relative_to: the folder the file's relative paths point from (empty: the file's own
// folder; a campaign's generated scenario points from its base scenario's).
std::expected<Scenario, core::InputError> LoadScenario(const std::filesystem::path& file,
                                                       const std::filesystem::path& relative_to = {});

// The main job's built-in default: the closed-loop rendezvous under strong light
// (scenarios/closed_loop/strong_light.yaml's values).
Scenario DefaultScenario();

}  // namespace homing::scenarios
