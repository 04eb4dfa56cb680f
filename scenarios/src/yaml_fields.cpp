#include "homing/scenarios/yaml_fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace homing::scenarios {

YamlFields::YamlFields(YAML::Node node, std::filesystem::path file, std::string path, std::filesystem::path folder)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), folder_(std::move(folder)) {
  if (folder_.empty()) folder_ = file_.parent_path();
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

template <typename T>
std::expected<void, core::InputError> YamlFields::ReadScalar(const std::string& key, T& value,
                                                             const char* type_name) const {
  if (!node_.IsMap() || !node_[key]) return {};
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) return std::unexpected(ErrorAt(key, fmt::format("must be a {}", type_name)));
  try {
    value = n.as<T>();
  } catch (const YAML::Exception&) {
    return std::unexpected(ErrorAt(key, fmt::format("'{}' is not a {}", n.Scalar(), type_name)));
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) return std::unexpected(ErrorAt(key, fmt::format("'{}' is not finite", n.Scalar())));
  }
  return {};
}

std::expected<void, core::InputError> YamlFields::Read(const std::string& key, double& value) const {
  return ReadScalar(key, value, "number");
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, int& value) const {
  return ReadScalar(key, value, "integer");
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, bool& value) const {
  return ReadScalar(key, value, "boolean");
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, std::string& value) const {
  return ReadScalar(key, value, "string");
}

std::expected<void, core::InputError> YamlFields::Read(const std::string& key, core::Vec3& value) const {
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
  return ReadList(*this, node_, key, value, "number");
}
std::expected<void, core::InputError> YamlFields::Read(const std::string& key, std::vector<std::string>& value) const {
  return ReadList(*this, node_, key, value, "string");
}

std::expected<std::vector<YamlFields>, core::InputError> YamlFields::Items(const std::string& key) const {
  std::vector<YamlFields> out;
  if (!node_.IsMap() || !node_[key]) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) return std::unexpected(ErrorAt(key, "must be a list"));
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) return std::unexpected(ErrorAt(key, fmt::format("item {} must be a map of fields", i)));
    out.emplace_back(n[i], file_, fmt::format("{}[{}]", FieldPath(key), i), folder_);
  }
  return out;
}

std::expected<YamlFields, core::InputError> YamlFields::Child(const std::string& key) const {
  if (!node_.IsMap() || !node_[key]) return YamlFields(YAML::Node(YAML::NodeType::Map), file_, FieldPath(key), folder_);
  const YAML::Node n = node_[key];
  if (!n.IsMap()) return std::unexpected(ErrorAt(key, "must be a map of fields"));
  return YamlFields(n, file_, FieldPath(key), folder_);
}

std::vector<std::string> YamlFields::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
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

std::expected<YamlFields, core::InputError> LoadYamlFile(const std::filesystem::path& file,
                                                         const std::filesystem::path& relative_to) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    return std::unexpected(core::InputError{file, 0, 0, "", "file does not exist"});
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::ParserException& e) {
    return std::unexpected(core::InputError{file, e.mark.line + 1, e.mark.column + 1, "", e.msg});
  } catch (const YAML::Exception& e) {
    return std::unexpected(core::InputError{file, 0, 0, "", e.what()});
  }
  if (!root.IsMap()) return std::unexpected(core::InputError{file, 1, 1, "", "a scenario file must be a YAML map"});
  return YamlFields(root, file, "", relative_to);
}

}  // namespace homing::scenarios
