// A parse's field log written back as YAML: the resolved scenario of a run (every field,
// the file's value or the default) and `homing run --print-defaults KIND`.
#include <fmt/format.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {
namespace {

// The log's paths as a tree in first-read order; "[k]" segments are list items.
struct FieldTree {
  std::string key;  // a map key, or "" for a list item
  const FieldRead* leaf = nullptr;
  std::vector<FieldTree> children;

  FieldTree& Child(const std::string& k) {
    for (auto& c : children)
      if (c.key == k) return c;
    children.push_back({k, nullptr, {}});
    return children.back();
  }
};

// "a.b[2].c" -> {"a", "b", "[2]", "c"}.
std::vector<std::string> Segments(const std::string& path) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : path) {
    if (c == '.' || c == '[') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
      if (c == '[') cur.push_back('[');
    } else if (c == ']') {
      cur.push_back(']');
      out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::string ValueText(const FieldRead& f) {
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  if (f.text) e << YAML::DoubleQuoted;
  e << f.value;
  return e.c_str();
}

std::string Comment(const FieldRead& f, bool comments) {
  if (!comments) return "";
  const std::string_view given = f.given ? "" : "default";
  if (f.range.empty()) return given.empty() ? "" : fmt::format("  # {}", given);
  return fmt::format("  # {}{}{}", given, given.empty() ? "" : "; ", f.range);
}

void Emit(const FieldTree& t, int indent, bool item_first, bool comments, std::string& out) {
  // A list item's first field shares the "- " line.
  const std::string pad = item_first ? fmt::format("{:{}}- ", "", indent - 2) : fmt::format("{:{}}", "", indent);
  if (t.leaf) {
    out += fmt::format("{}{}: {}{}\n", pad, t.key, ValueText(*t.leaf), Comment(*t.leaf, comments));
    return;
  }
  out += fmt::format("{}{}:\n", pad, t.key);
  for (const FieldTree& c : t.children) {
    if (!c.key.empty() && c.key.front() == '[') {  // a list item: its fields, the first after "- "
      bool first = true;
      for (const FieldTree& f : c.children) {
        Emit(f, indent + 4, first, comments, out);
        first = false;
      }
    } else {
      Emit(c, indent + 2, false, comments, out);
    }
  }
}

}  // namespace

std::string FieldLogYaml(const FieldLog& log, bool comments) {
  FieldTree root;
  for (const FieldRead& f : log) {
    FieldTree* node = &root;
    for (const std::string& s : Segments(f.path)) node = &node->Child(s);
    node->leaf = &f;  // a field read twice keeps its last value
  }
  std::string out;
  for (const FieldTree& c : root.children) Emit(c, 0, false, comments, out);
  return out;
}

}  // namespace homing::scenarios
