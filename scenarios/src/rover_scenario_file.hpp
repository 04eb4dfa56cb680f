#pragma once
// `kind: rover`, `kind: rover_slopes`, `kind: rover_drive` and `kind: rover_images` scenario files (private to
// scenarios/; LoadScenario dispatches here).
#include <expected>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/rover_campaign.hpp"
#include "homing/scenarios/rover_drive.hpp"
#include "homing/scenarios/rover_images.hpp"
#include "homing/scenarios/rover_slopes.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

std::expected<RoverCampaignConfig, core::InputError> ParseRoverCampaign(const YamlFields& root);
std::expected<RoverSlopesConfig, core::InputError> ParseRoverSlopes(const YamlFields& root);
std::expected<RoverDriveConfig, core::InputError> ParseRoverDrive(const YamlFields& root);
std::expected<RoverImagesConfig, core::InputError> ParseRoverImages(const YamlFields& root);

}  // namespace homing::scenarios
