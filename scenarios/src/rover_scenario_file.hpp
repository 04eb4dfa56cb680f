#pragma once
// `kind: rover` and `kind: rover_slopes` scenario files (private to scenarios/; LoadScenario dispatches here).
#include <expected>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/rover_campaign.hpp"
#include "homing/scenarios/rover_slopes.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

std::expected<RoverCampaignConfig, core::InputError> ParseRoverCampaign(const YamlFields& root);
std::expected<RoverSlopesConfig, core::InputError> ParseRoverSlopes(const YamlFields& root);

}  // namespace homing::scenarios
