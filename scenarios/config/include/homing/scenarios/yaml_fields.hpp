#pragma once
// Typed reads from a YAML scenario with errors that name file, line, column and the
// full field path (e.g. "camera.baseline_m"). Unknown keys are errors too, so a typo
// never silently falls back to a default.
#include <yaml-cpp/yaml.h>

#include <expected>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "homing/core/input_error.hpp"
#include "homing/core/types.hpp"

namespace homing::scenarios {

// A number's allowed interval, both ends included, and its unit for messages.
struct Range {
  double lo = 0.0, hi = 0.0;
  std::string_view unit = "";
  std::string ToString() const;  // "[0, 100] px"
};

// One field a parser read, in reading order: its full path ("render.distortion.k1",
// "surfaces[1].slip"), the value it took (the file's, or the default the parser kept),
// whether the file gave it, and its range where it has one. The log of a whole parse is
// the resolved scenario a run writes and what `--print-defaults` prints.
struct FieldRead {
  std::string path;
  YAML::Node value;
  bool given = false;
  bool text = false;    // a string field: written quoted
  bool number = false;  // a scalar number (int or double): every one has a range
  std::string range;
};
using FieldLog = std::vector<FieldRead>;

class YamlFields {
 public:
  // folder: where relative paths in the file point from (empty: the file's own folder).
  YamlFields(YAML::Node node, std::filesystem::path file, std::string path, std::filesystem::path folder = {});

  // Reads `key` if present (keeping `value` as the default otherwise).
  std::expected<void, core::InputError> Read(const std::string& key, double& value) const;
  std::expected<void, core::InputError> Read(const std::string& key, int& value) const;
  std::expected<void, core::InputError> Read(const std::string& key, bool& value) const;
  std::expected<void, core::InputError> Read(const std::string& key, std::string& value) const;
  // A list of three numbers, e.g. [0.3, 0.2, 0.9].
  std::expected<void, core::InputError> Read(const std::string& key, core::Vec3& value) const;
  // A list of numbers or of strings, e.g. [0.3, 0.5] or [C1, C2] (absent: unchanged).
  std::expected<void, core::InputError> Read(const std::string& key, std::vector<double>& value) const;
  std::expected<void, core::InputError> Read(const std::string& key, std::vector<std::string>& value) const;
  // The maps of a list of maps (absent: empty).
  std::expected<std::vector<YamlFields>, core::InputError> Items(const std::string& key) const;
  // Item `index` of a list the file does not give: an empty map at "key[index]", whose reads
  // keep (and log as defaults) the values a reader starts from, so that a default list of
  // maps prints as its fields (--print-defaults, the resolved scenario).
  YamlFields DefaultItem(const std::string& key, std::size_t index) const;
  // A nested map; an absent key gives an empty map.
  std::expected<YamlFields, core::InputError> Child(const std::string& key) const;
  // The map's keys in file order (a map of user-chosen names, e.g. materials: {name: class}).
  std::vector<std::string> Keys() const;
  // Fails on any key not in `allowed`.
  std::expected<void, core::InputError> AllowOnly(std::initializer_list<const char*> allowed) const;
  std::expected<void, core::InputError> AllowOnly(const std::vector<std::string>& allowed) const;
  // Reads a number whose range its reader declares (a registered component's field).
  std::expected<void, core::InputError> Read(const std::string& key, double& value, const Range& range) const;
  std::expected<void, core::InputError> Read(const std::string& key, int& value, const Range& range) const;

  // A typed field error (its field a path from this map: "drive.goal_distance_m",
  // "surfaces[1].slip_mean") at that field where the file has it (a scalar's value, a block's key), else at the
  // deepest part of the path it has.
  core::InputError ErrorAtField(const core::InputError& field_error) const;

  // Points at the key's value (or, with at_key, at the key itself).
  core::InputError ErrorAt(const std::string& key, std::string message, bool at_key = false) const;
  const std::filesystem::path& file() const { return file_; }
  // The key's value as parsed (a null node when absent), for values of any shape.
  YAML::Node Raw(const std::string& key) const;
  // Every field read so far through this map, its children and the maps it came from.
  const FieldLog& log() const { return *log_; }
  // Whether a file the scenario names exists as a regular file. A schema listing
  // (`--print-defaults`) reads placeholder names and does not look for them.
  bool FileExists(const std::filesystem::path& p) const;
  void SetCheckFiles(bool check) { *check_files_ = check; }
  const YAML::Node& node() const { return node_; }
  // A path given in the file: relative ones are relative to the file's folder (or the
  // folder it was loaded relative to: a campaign's generated scenarios) ("" stays "").
  std::filesystem::path PathOf(const std::string& value) const {
    if (value.empty()) return {};
    const std::filesystem::path p(value);
    return p.is_absolute() ? p : folder_ / p;
  }

 private:
  // The mark of the deepest part of a dotted path the file has; false where it has none.
  bool MarkOf(const std::string& path, YAML::Mark& mark) const;
  template <typename T>
  std::expected<void, core::InputError> ReadScalar(const std::string& key, T& value, const char* type_name) const;
  std::string FieldPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::expected<void, core::InputError> ReadVec3(const std::string& key, core::Vec3& value) const;
  void Log(const std::string& key, YAML::Node value, bool text = false, bool number = false) const;
  YamlFields Sub(YAML::Node node, std::string path) const;
  template <typename T>
  std::expected<void, core::InputError> CheckRange(const std::string& key, T value, const Range& range) const;

  YAML::Node node_;
  std::filesystem::path file_;
  std::string path_;
  std::filesystem::path folder_;
  std::shared_ptr<FieldLog> log_ = std::make_shared<FieldLog>();
  std::shared_ptr<bool> check_files_ = std::make_shared<bool>(true);  // shared with children
};

// The largest scenario file read (a scenario is a page of settings).
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{4} << 20;

// Parses a YAML file into a root map; errors carry the parser's line and column.
// relative_to: the folder relative paths point from (empty: the file's own).
std::expected<YamlFields, core::InputError> LoadYamlFile(const std::filesystem::path& file,
                                                         const std::filesystem::path& relative_to = {});
// The same checks on text already in memory; `file` names it in errors (a built-in
// scenario's name) and is where its relative paths point from unless relative_to is set.
std::expected<YamlFields, core::InputError> LoadYamlText(const std::string& text, const std::filesystem::path& file,
                                                         const std::filesystem::path& relative_to = {});

// The log as a YAML scenario in the file's nesting, one field per line; with comments,
// each line says "default" where the file did not give the field, and the field's range.
std::string FieldLogYaml(const FieldLog& log, bool comments);

}  // namespace homing::scenarios
