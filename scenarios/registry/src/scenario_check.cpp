#include <charconv>
#include <string>
#include <vector>

#include "homing/scenarios/kind.hpp"
#include "homing/scenarios/scenario_file.hpp"

namespace homing::scenarios {
namespace {

// Drops the field at `path` ("camera.baseline_m", "surfaces[1].slip") from the tree; false
// when the tree has no such key (a required field, `kind`, a cross-field check).
bool RemoveField(YAML::Node& tree, const std::string& path) {
  if (path.empty() || path == "kind") return false;
  YAML::Node node = tree;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = path.find_first_of(".[", start);
    const std::string key = path.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!node.IsMap() || key.empty() || !node[key]) return false;
    if (end == std::string::npos) return node.remove(key);
    node.reset(node[key]);
    start = end + 1;
    if (path[end] == '[') {  // an item of a list of maps: "[k]" then ".field"
      const std::size_t close = path.find(']', start);
      if (close == std::string::npos || !node.IsSequence()) return false;
      std::size_t k = 0;  // from_chars: a malformed index is "not found", never an exception
      const auto [ptr, ec] = std::from_chars(path.data() + start, path.data() + close, k);
      if (ec != std::errc() || ptr != path.data() + close || k >= node.size()) return false;
      node.reset(node[k]);
      if (close + 1 >= path.size() || path[close + 1] != '.') return false;
      start = close + 2;
    }
  }
}

}  // namespace

std::expected<LoadedScenario, std::vector<core::InputError>> CheckScenarioFile(
    const std::filesystem::path& file, const std::filesystem::path& relative_to) {
  auto root = LoadYamlFile(file, relative_to);
  if (!root) return std::unexpected(std::vector<core::InputError>{root.error()});
  YAML::Node tree = root->node();  // shared, not cloned: a clone loses the marks (line:column)
  std::vector<core::InputError> errors;
  for (int round = 0; round < 200; ++round) {  // each round drops one field of the file
    const YamlFields fields(tree, file, "", relative_to);
    auto loaded = LoadScenarioFields(fields);
    if (loaded) {
      const Kind* kind = KindRegistry::Global().Find(loaded->scenario.kind());
      if (kind != nullptr && kind->check_files)
        for (auto& e : kind->check_files(fields, loaded->scenario)) errors.push_back(std::move(e));
      if (errors.empty()) return std::move(*loaded);
      break;
    }
    errors.push_back(loaded.error());
    // A problem inside another file (a .cao the scenario names) is that file's: stop there.
    if (loaded.error().file != file || !RemoveField(tree, loaded.error().field)) break;
  }
  return std::unexpected(std::move(errors));
}

}  // namespace homing::scenarios
