#pragma once
// `kind: nn_tracker` scenario files (the kind's parser reads through it).
#include <expected>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/nn_drive.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

std::expected<NnDriveConfig, core::InputError> ParseNnDrive(const YamlFields& root);

}  // namespace homing::scenarios
