#pragma once
// `kind: nn_tracker` scenario files (private to scenarios/; LoadScenario dispatches here).
#include <expected>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/nn_drive.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

std::expected<NnDriveConfig, core::InputError> ParseNnDrive(const YamlFields& root);

}  // namespace homing::scenarios
