#pragma once
// The scenario fields of a rendezvous target and of .cao distance bands, shared
// by the open-loop, translation-sweep, closed-loop and sequence readers.
#include <expected>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/sequence.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

// modalities: [edge, klt] (either or both; absent: edges only).
std::expected<void, core::InputError> ReadModalities(const YamlFields& f, std::vector<std::string>& names);
// models: [{cao, name, min_distance_m, max_distance_m, sample_step_px, search_range_px,
// max_iterations, modalities}, ...] of `parent` (absent: empty); with allow_mesh_edges (a
// target's bands) `cao` may be left out, the edges then derived from the mesh, with
// {crease_deg, detail_distance_m, min_edge_px}.
std::expected<void, core::InputError> ReadModelBands(const YamlFields& parent, std::vector<ModelBand>& bands,
                                                     bool allow_mesh_edges = false);
// target: {mesh, scale, docking_axis, materials: {name: class}, models: [...], wing_angle_deg};
// paths relative to the scenario's folder; checked against TargetSpec::Validate at the block.
std::expected<void, core::InputError> ReadTarget(const YamlFields& root, TargetSpec& target);

}  // namespace homing::scenarios
