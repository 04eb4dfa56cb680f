#pragma once
// Scenario files: YAML with a `kind` that selects the job. The built-in default is
// what `homing run` does without a file.
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/scenario.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

// relative_to: the folder the file's relative paths point from (empty: the file's own
// folder; a campaign's generated scenario points from its base scenario's).
std::expected<Scenario, core::InputError> LoadScenario(const std::filesystem::path& file,
                                                       const std::filesystem::path& relative_to = {});

// A scenario with every field its parser read: the file's values and the defaults it kept
// (FieldLogYaml writes it as the run's resolved scenario.yaml).
struct LoadedScenario {
  Scenario scenario;
  FieldLog fields;
};
std::expected<LoadedScenario, core::InputError> LoadScenarioFile(const std::filesystem::path& file,
                                                                 const std::filesystem::path& relative_to = {});
// A scenario from its parsed YAML (the first problem found).
std::expected<LoadedScenario, core::InputError> LoadScenarioFields(const YamlFields& root);
// Every problem of a scenario file, not only the first: each bad field is reported at its
// line and then dropped (its default stands in) so that the parse goes on to the next;
// then every file it names is opened and checked (cameras, poses, .cao, meshes, each
// image and its size). What `homing validate` and `homing run` do before any work.
std::expected<LoadedScenario, std::vector<core::InputError>> CheckScenarioFile(
    const std::filesystem::path& file, const std::filesystem::path& relative_to = {});
// Scenario text in memory; `name` stands for the file in errors.
std::expected<LoadedScenario, core::InputError> LoadScenarioText(const std::string& text,
                                                                 const std::filesystem::path& name,
                                                                 const std::filesystem::path& relative_to = {});

// The kinds a scenario's `kind:` may name, and one kind's defaults as commented YAML
// (`homing run --print-defaults KIND`): every field its parser reads, with its range.
std::vector<std::string> ScenarioKinds();
std::expected<std::string, core::InputError> DefaultsYaml(const std::string& kind);

// The main job's built-in default: the closed-loop rendezvous under strong light
// (scenarios/closed_loop/strong_light.yaml's values).
Scenario DefaultScenario();
LoadedScenario DefaultLoadedScenario();

}  // namespace homing::scenarios
