#pragma once
// The files a parsed scenario names, opened and checked (private to scenarios/): camera,
// pose, .cao and mesh files, every image of a sequence and every stereo pair. Each problem
// is one error: at the referenced file's own line where it has one, else at the field.
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/scenario_file.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

std::vector<core::InputError> CheckReferences(const YamlFields& root, const Scenario& scenario);

}  // namespace homing::scenarios
