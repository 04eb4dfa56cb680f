#include "homing/scenarios/yaml_fields.hpp"
#include "homing/core/yaml_nesting.hpp"

#include "field_ranges.hpp"
#include "homing/core/atomic_file.hpp"
#include "homing/scenarios/homing_try.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

namespace homing::scenarios {
namespace {
std::string Shown(const std::string& s) { return core::ShownInput(s); }
}  // namespace

YamlFields::YamlFields(YAML::Node node, std::filesystem::path file, std::string path, std::filesystem::path folder)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), folder_(std::move(folder)) {
  if (folder_.empty()) folder_ = file_.parent_path();
}

namespace {
template <typename T>
YAML::Node ListNode(const std::vector<T>& values) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const T& v : values) {
    if constexpr (std::is_same_v<T, std::string>)
      list.push_back(v);
    else
      list.push_back(fmt::format("{}", v));
  }
  return list;
}
}  // namespace

std::string Range::ToString() const {
  return unit.empty() ? fmt::format("[{}, {}]", lo, hi) : fmt::format("[{}, {}] {}", lo, hi, unit);
}

YamlFields YamlFields::Sub(YAML::Node node, std::string path) const {
  YamlFields f(std::move(node), file_, std::move(path), folder_);
  f.log_ = log_;
  f.check_files_ = check_files_;
  return f;
}

bool YamlFields::FileExists(const std::filesystem::path& p) const {
  std::error_code ec;
  return !*check_files_ || std::filesystem::is_regular_file(p, ec);
}

void YamlFields::Log(const std::string& key, YAML::Node value, bool text, bool number) const {
  const bool given = node_.IsMap() && node_[key];
  log_->push_back({FieldPath(key), std::move(value), given, text, number, ""});
}

YAML::Node YamlFields::Raw(const std::string& key) const {
  YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  if (n) Log(key, YAML::Clone(n));
  return n;
}

core::InputError YamlFields::ErrorAt(const std::string& key, std::string message, bool at_key) const {
  YAML::Mark mark = node_.Mark();
  if (node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.as<std::string>() == key) mark = at_key ? kv.first.Mark() : kv.second.Mark();
    }
  }
  return core::InputError{file_, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0,
                          FieldPath(key), std::move(message)};
}

bool YamlFields::MarkOf(const std::string& path, YAML::Mark& mark) const {
  // Walk the path's map keys as far as the file has them ("surfaces[1].slip" -> surfaces, slip).
  YAML::Node node = node_;
  bool found = false;
  std::size_t start = 0;
  while (start < path.size()) {
    const std::size_t end = path.find_first_of(".[", start);
    const std::string key = path.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!node.IsMap() || key.empty() || !node[key]) break;
    // A scalar's own position; a block's (a map or a list) where its key stands.
    for (const auto& kv : node)
      if (kv.first.Scalar() == key) mark = kv.second.IsScalar() ? kv.second.Mark() : kv.first.Mark();
    node.reset(node[key]);
    found = true;
    if (end == std::string::npos) break;
    start = path.find('.', end);
    if (start == std::string::npos) break;
    ++start;
  }
  return found;
}

core::InputError YamlFields::ErrorAtField(const core::InputError& field_error) const {
  YAML::Mark mark;
  const bool found = MarkOf(field_error.field, mark);
  core::InputError e = found ? core::InputError{file_, mark.line + 1, mark.column + 1, "", ""} : ErrorAt("kind", "");
  e.field = FieldPath(field_error.field), e.message = field_error.message;
  return e;
}

template <typename T>
std::expected<void, core::InputError> YamlFields::ReadScalar(const std::string& key, T& value,
                                                             const char* type_name) const {
  if (node_.IsMap() && node_[key]) {
    const YAML::Node n = node_[key];
    if (!n.IsScalar()) return std::unexpected(ErrorAt(key, fmt::format("must be {}", type_name)));
    try {
      value = n.as<T>();
    } catch (const YAML::Exception&) {
      return std::unexpected(ErrorAt(key, fmt::format("'{}' is not {}", Shown(n.Scalar()), type_name)));
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value))
        return std::unexpected(ErrorAt(key, fmt::format("'{}' is not finite", Shown(n.Scalar()))));
    }
  }
  if constexpr (std::is_same_v<T, std::string>) {
    Log(key, YAML::Node(value), true);
  } else if constexpr (std::is_same_v<T, bool>) {
    Log(key, YAML::Node(value ? "true" : "false"));
  } else {
    Log(key, YAML::Node(fmt::format("{}", value)), false, true);  // shortest text that reads back the same
    // Every number has its range (field_ranges.cpp); one the table lacks fails the test that
    // reads every kind's fields (run_report_test.cpp), not a user's run.
    if (const auto range = FieldRange(FieldPath(key))) return CheckRange(key, value, *range);
  }
  return {};
}

template <typename T>
std::expected<void, core::InputError> YamlFields::CheckRange(const std::string& key, T value,
                                                             const Range& range) const {
  if (!log_->empty() && log_->back().path == FieldPath(key)) log_->back().range = range.ToString();
  if (!(value >= range.lo && value <= range.hi))
    return std::unexpected(ErrorAt(key, fmt::format("{} is out of range: must be in {}", value, range.ToString())));
  return {};
}

std::expected<void, core::InputError> YamlFields::Read(const std::string& key, double& value) const {
  return ReadScalar(key, value, "a number");
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, int& value) const {
  return ReadScalar(key, value, "an integer");
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, bool& value) const {
  return ReadScalar(key, value, "a boolean");
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, std::string& value) const {
  return ReadScalar(key, value, "a string");
}

std::expected<void, core::InputError> YamlFields::Read(const std::string& key, core::Vec3& value) const {
  auto ok = ReadVec3(key, value);
  if (!ok) return ok;
  Log(key, ListNode(std::vector<double>{value[0], value[1], value[2]}), false, true);
  const auto range = FieldRange(FieldPath(key));
  if (!range) return {};
  for (int i = 0; i < 3; ++i)
    if (auto in = CheckRange(key, value[i], *range); !in)
      return std::unexpected(ErrorAt(key, fmt::format("element {}: {}", i, in.error().message)));
  return {};
}

std::expected<void, core::InputError> YamlFields::ReadVec3(const std::string& key, core::Vec3& value) const {
  if (!node_.IsMap() || !node_[key]) return {};
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) return std::unexpected(ErrorAt(key, "must be a list of 3 numbers"));
  for (int i = 0; i < 3; ++i) {
    try {
      value[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      return std::unexpected(ErrorAt(key, fmt::format("element {} is not a number", i)));
    }
    if (!std::isfinite(value[i])) return std::unexpected(ErrorAt(key, fmt::format("element {} is not finite", i)));
  }
  return {};
}

template <typename T>
static std::expected<void, core::InputError> ReadList(const YamlFields& f, const YAML::Node& node,
                                                      const std::string& key, std::vector<T>& value,
                                                      const char* type_name) {
  if (!node.IsMap() || !node[key]) return {};
  const YAML::Node n = node[key];
  if (!n.IsSequence() || n.size() == 0) {
    return std::unexpected(f.ErrorAt(key, fmt::format("must be a non-empty list of {}s", type_name)));
  }
  std::vector<T> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      if (!n[i].IsScalar()) throw YAML::Exception(n[i].Mark(), "not a scalar");
      out.push_back(n[i].as<T>());
    } catch (const YAML::Exception&) {
      return std::unexpected(f.ErrorAt(key, fmt::format("element {} is not a {}", i, type_name)));
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(out.back()))
        return std::unexpected(f.ErrorAt(key, fmt::format("element {} is not finite", i)));
    }
  }
  value = std::move(out);
  return {};
}

std::expected<void, core::InputError> YamlFields::Read(const std::string& key, std::vector<double>& value) const {
  auto ok = ReadList(*this, node_, key, value, "number");
  if (!ok || value.empty()) return ok;  // an empty default stays absent (a list is never empty)
  Log(key, ListNode(value), false, true);
  const auto range = FieldRange(FieldPath(key));
  if (!range) return {};
  for (std::size_t i = 0; i < value.size(); ++i)
    if (auto in = CheckRange(key, value[i], *range); !in)
      return std::unexpected(ErrorAt(key, fmt::format("element {}: {}", i, in.error().message)));
  return {};
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, std::vector<std::string>& value) const {
  auto ok = ReadList(*this, node_, key, value, "string");
  if (ok && !value.empty()) Log(key, ListNode(value), true);
  return ok;
}

std::expected<std::vector<YamlFields>, core::InputError> YamlFields::Items(const std::string& key) const {
  std::vector<YamlFields> out;
  if (!node_.IsMap() || !node_[key]) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) return std::unexpected(ErrorAt(key, "must be a list"));
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) return std::unexpected(ErrorAt(key, fmt::format("item {} must be a map of fields", i)));
    out.push_back(Sub(n[i], fmt::format("{}[{}]", FieldPath(key), i)));
  }
  return out;
}

YamlFields YamlFields::DefaultItem(const std::string& key, std::size_t index) const {
  return Sub(YAML::Node(YAML::NodeType::Map), fmt::format("{}[{}]", FieldPath(key), index));
}

std::expected<YamlFields, core::InputError> YamlFields::Child(const std::string& key) const {
  if (!node_.IsMap() || !node_[key]) return Sub(YAML::Node(YAML::NodeType::Map), FieldPath(key));
  const YAML::Node n = node_[key];
  if (!n.IsMap()) return std::unexpected(ErrorAt(key, "must be a map of fields"));
  return Sub(n, FieldPath(key));
}

std::vector<std::string> YamlFields::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

std::expected<void, core::InputError> YamlFields::AllowOnly(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) return {};
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return std::unexpected(ErrorAt(key, fmt::format("unknown field (expected one of: {})", list), true));
    }
  }
  return {};
}

std::expected<void, core::InputError> YamlFields::Read(const std::string& key, double& value,
                                                       const Range& range) const {
  HOMING_TRY(ReadScalar(key, value, "a number"));
  return CheckRange(key, value, range);
}

std::expected<void, core::InputError> YamlFields::Read(const std::string& key, int& value, const Range& range) const {
  HOMING_TRY(ReadScalar(key, value, "an integer"));
  return CheckRange(key, value, range);
}

std::expected<void, core::InputError> YamlFields::AllowOnly(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) return {};
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      return std::unexpected(ErrorAt(key, fmt::format("unknown field (expected one of: {})", list), true));
    }
  }
  return {};
}

namespace {

core::InputError ErrorAtMark(const std::filesystem::path& file, const YAML::Mark& m, std::string message) {
  return core::InputError{file, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, "", std::move(message)};
}

// What yaml-cpp accepts and a scenario must not: keys that are lists or maps, duplicate
// keys (yaml-cpp keeps the first silently), nesting beyond any scenario's.
std::optional<core::InputError> CheckTree(const YAML::Node& n, const std::filesystem::path& file, int depth) {
  if (depth > 32) return ErrorAtMark(file, n.Mark(), "nested deeper than 32 levels");
  if (n.IsSequence()) {
    for (const auto& item : n)
      if (auto e = CheckTree(item, file, depth + 1)) return e;
  }
  if (!n.IsMap()) return std::nullopt;
  std::map<std::string, int> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) return ErrorAtMark(file, kv.first.Mark(), "a key must be a name, not a list or a map");
    const std::string key = kv.first.Scalar();
    if (auto it = seen.find(key); it != seen.end())
      return ErrorAtMark(file, kv.first.Mark(),
                         fmt::format("duplicate key '{}' (first at line {})", Shown(key), it->second));
    seen[key] = kv.first.Mark().line + 1;
    if (auto e = CheckTree(kv.second, file, depth + 1)) return e;
  }
  return std::nullopt;
}

// Lines that yaml-cpp would not read: a second document after `---`, an indented first
// key (yaml-cpp then drops every later top-level key), a top-level key the parse lost.
std::optional<core::InputError> CheckLines(const std::string& text, const YAML::Node& root,
                                           const std::filesystem::path& file) {
  std::istringstream in(text);
  std::string line;
  bool content = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#' || line[first] == '%') continue;
    if (line.rfind("---", 0) == 0 || line.rfind("...", 0) == 0) {
      if (content) return core::InputError{file, n, 1, "", "a second YAML document: a scenario is one document"};
      continue;
    }
    if (!content && first > 0 && root.IsMap())
      return core::InputError{file, n, static_cast<int>(first) + 1, "",
                              "the first key is indented: top-level keys start in column 1"};
    content = true;
    const auto colon = line.find(':');
    if (first != 0 || colon == std::string::npos || line[0] == '-' || line[0] == '[' || line[0] == '{' ||
        line[0] == '"' || line[0] == '\'')
      continue;
    std::string key = line.substr(0, colon);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    if (root.IsMap() && !key.empty() && key.find_first_of(" #") == std::string::npos && !root[key])
      return core::InputError{file, n, 1, Shown(key), "this key was not read: the YAML above it is malformed"};
  }
  return std::nullopt;
}

}  // namespace

std::expected<YamlFields, core::InputError> LoadYamlFile(const std::filesystem::path& file,
                                                         const std::filesystem::path& relative_to) {
  auto text = core::ReadTextFile(file, kMaxScenarioBytes);
  if (!text) return std::unexpected(core::InputError{file, 0, 0, "", core::WithoutFilePrefix(text.error(), file)});
  return LoadYamlText(*text, file, relative_to);
}

std::expected<YamlFields, core::InputError> LoadYamlText(const std::string& text, const std::filesystem::path& file,
                                                         const std::filesystem::path& relative_to) {
  if (text.size() > kMaxScenarioBytes)
    return std::unexpected(core::InputError{file, 0, 0, "", "larger than a scenario can be (4 MiB)"});
  if (auto e = core::CheckYamlNesting(text, file)) return std::unexpected(*e);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    return std::unexpected(core::InputError{file, e.mark.line + 1, e.mark.column + 1, "", e.msg});
  } catch (const YAML::Exception& e) {
    return std::unexpected(core::InputError{file, 0, 0, "", e.what()});
  }
  if (!root.IsMap()) return std::unexpected(core::InputError{file, 1, 1, "", "a scenario file must be a YAML map"});
  if (auto e = CheckTree(root, file, 0)) return std::unexpected(*e);
  if (auto e = CheckLines(text, root, file)) return std::unexpected(*e);
  return YamlFields(root, file, "", relative_to);
}

}  // namespace homing::scenarios
