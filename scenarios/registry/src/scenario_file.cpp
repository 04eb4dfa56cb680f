#include "homing/scenarios/scenario_file.hpp"

#include <fmt/format.h>

#include "homing/scenarios/kind.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

std::expected<LoadedScenario, core::InputError> LoadScenarioFields(const YamlFields& root) {
  std::string kind;
  if (auto ok = root.Read("kind", kind); !ok) return std::unexpected(ok.error());
  const KindRegistry& kinds = KindRegistry::Global();
  if (kind.empty()) return std::unexpected(root.ErrorAt("kind", "missing (one of: " + kinds.NameList() + ")"));
  const Kind* k = kinds.Find(kind);
  if (k == nullptr)
    return std::unexpected(
        root.ErrorAt("kind", fmt::format("unknown kind '{}' (one of: {})", core::ShownInput(kind), kinds.NameList())));
  auto scenario = k->parse(root);
  if (!scenario) return std::unexpected(scenario.error());
  return LoadedScenario{std::move(*scenario), root.log()};
}

std::vector<std::string> ScenarioKinds() { return KindRegistry::Global().Names(); }

std::expected<LoadedScenario, core::InputError> LoadScenarioFile(const std::filesystem::path& file,
                                                                 const std::filesystem::path& relative_to) {
  auto root = LoadYamlFile(file, relative_to);
  if (!root) return std::unexpected(root.error());
  return LoadScenarioFields(*root);
}

std::expected<LoadedScenario, core::InputError> LoadScenarioText(const std::string& text,
                                                                 const std::filesystem::path& name,
                                                                 const std::filesystem::path& relative_to) {
  auto root = LoadYamlText(text, name, relative_to);
  if (!root) return std::unexpected(root.error());
  return LoadScenarioFields(*root);
}

std::expected<Scenario, core::InputError> LoadScenario(const std::filesystem::path& file,
                                                       const std::filesystem::path& relative_to) {
  auto loaded = LoadScenarioFile(file, relative_to);
  if (!loaded) return std::unexpected(loaded.error());
  return std::move(loaded->scenario);
}

std::expected<std::string, core::InputError> DefaultsYaml(const std::string& kind) {
  std::string text = fmt::format("kind: \"{}\"\n", kind);
  if (const Kind* k = KindRegistry::Global().Find(kind)) text += k->required_yaml;
  auto root = LoadYamlText(text, "<defaults of " + kind + ">");
  if (!root) return std::unexpected(root.error());
  root->SetCheckFiles(false);
  auto loaded = LoadScenarioFields(*root);
  if (!loaded) return std::unexpected(loaded.error());
  for (FieldRead& f : loaded->fields) {
    if (!f.given || f.path == "kind") continue;  // a placeholder: the only fields given
    f.range = f.range.empty() ? "required (e.g. this)" : "required (e.g. this); " + f.range;
  }
  std::string listing = FieldLogYaml(loaded->fields, true);
  // The optional blocks, each example on its own (some exclude each other), as comments: the
  // listing stays a scenario that parses to the defaults.
  const Kind* k = KindRegistry::Global().Find(kind);
  for (const std::string& optional_text : k != nullptr ? k->optional_yaml : std::vector<std::string>{}) {
    auto with = LoadYamlText(text + optional_text, "<optional fields of " + kind + ">");
    if (!with) return std::unexpected(with.error());
    with->SetCheckFiles(false);
    auto optional = LoadScenarioFields(*with);
    if (!optional) return std::unexpected(optional.error());
    FieldLog extra;
    for (FieldRead& f : optional->fields) {
      const bool known = std::ranges::any_of(loaded->fields, [&](const FieldRead& g) { return g.path == f.path; });
      if (known) continue;
      if (f.given) f.range = f.range.empty() ? "optional (e.g. this)" : "optional (e.g. this); " + f.range;
      extra.push_back(std::move(f));
    }
    if (extra.empty()) continue;
    listing += "# optional, e.g.:\n";
    const std::string block = FieldLogYaml(extra, true);
    for (std::size_t at = 0; at < block.size();) {
      const std::size_t end = block.find('\n', at);
      listing += "# " + block.substr(at, end - at) + "\n";
      at = end == std::string::npos ? block.size() : end + 1;
    }
  }
  return listing;
}

LoadedScenario DefaultLoadedScenario() {
  // The closed loop's own defaults are seed 004 IV.E's strong-light run (strong_light.yaml).
  auto loaded = LoadScenarioText("kind: closed_loop\nname: default_closed_loop_rendezvous\n", "<built-in default>");
  return std::move(*loaded);  // the built-in text parses (tested)
}

Scenario DefaultScenario() { return DefaultLoadedScenario().scenario; }

}  // namespace homing::scenarios
