#pragma once
// The allowed interval of every number a scenario or campaign file holds, by the field's
// path ("render.read_noise_electrons", "surfaces[].slip": list indices dropped). One table
// for every kind, so that no number reaches a run unchecked (negative noise,
// 1e9-degree angles and 1e300 lens terms were accepted): YamlFields looks each number up
// as it reads it. The bounds are physical or operational limits (what a sensor, a mission
// or a run of reasonable size can be), not the shipped values; the kinds' own checks add
// the cross-field ones (min < max, a band's order).
#include <optional>
#include <string_view>

#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

// The range of the field at `path` (with "[k]" indices or without), if the table has it.
std::optional<Range> FieldRange(std::string_view path);

}  // namespace homing::scenarios
