#pragma once
// A parameter struct's user-settable fields declared once: name, member, range, unit and
// what it does. A component that is built by name (a tracker modality) publishes its
// fields so that a scenario reader can read and range-check them without knowing the
// component, `--print-defaults` can list them, and values set by name are applied to the
// typed struct with a field error (never text) for an unknown name or a value out of range.
#include <cmath>
#include <cstdio>
#include <expected>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "homing/core/input_error.hpp"

namespace homing::core {

enum class OptionType { kReal, kInteger, kBoolean };

struct OptionField {
  std::string name;
  OptionType type = OptionType::kReal;
  double min = 0.0, max = 0.0;  // both included (booleans: 0 and 1)
  std::string unit;
  double default_value = 0.0;  // of a default-constructed struct
  std::string doc;
};

// Values set by field name; booleans are 0 or 1, integers whole numbers.
using OptionValues = std::map<std::string, double, std::less<>>;

template <typename Params>
class OptionTable {
 public:
  OptionTable& Real(std::string name, double Params::*member, double min, double max, std::string unit,
                    std::string doc) {
    entries_.push_back({{std::move(name), OptionType::kReal, min, max, std::move(unit), 0.0, std::move(doc)}, member});
    return *this;
  }
  OptionTable& Integer(std::string name, int Params::*member, int min, int max, std::string unit, std::string doc) {
    entries_.push_back(
        {{std::move(name), OptionType::kInteger, double(min), double(max), std::move(unit), 0.0, std::move(doc)},
         member});
    return *this;
  }
  OptionTable& Boolean(std::string name, bool Params::*member, std::string doc) {
    entries_.push_back({{std::move(name), OptionType::kBoolean, 0.0, 1.0, "", 0.0, std::move(doc)}, member});
    return *this;
  }

  // The fields, each with its default (a default-constructed struct's).
  std::vector<OptionField> Fields() const {
    static const Params defaults{};
    std::vector<OptionField> out;
    for (const Entry& e : entries_) {
      OptionField f = e.field;
      f.default_value = Value(defaults, e.member);
      out.push_back(std::move(f));
    }
    return out;
  }

  // `params` with `values` applied; the error names the field (`prefix` + name).
  std::expected<Params, InputError> Apply(const OptionValues& values, Params params = {},
                                          const std::string& prefix = "") const {
    for (const auto& [name, value] : values) {
      const Entry* e = Find(name);
      if (e == nullptr) return std::unexpected(InputError{{}, 0, 0, prefix + name, "is not a field of " + Known()});
      if (auto bad = Check(e->field, value)) return std::unexpected(InputError{{}, 0, 0, prefix + name, *bad});
      std::visit([&](auto member) { Set(params.*member, value); }, e->member);
    }
    return params;
  }

  // Every field of `params` within its range (a struct built in code, not read).
  std::expected<void, InputError> CheckValues(const Params& params, const std::string& prefix = "") const {
    for (const Entry& e : entries_) {
      if (auto bad = Check(e.field, Value(params, e.member)))
        return std::unexpected(InputError{{}, 0, 0, prefix + e.field.name, *bad});
    }
    return {};
  }

 private:
  using Member = std::variant<double Params::*, int Params::*, bool Params::*>;
  struct Entry {
    OptionField field;
    Member member;
  };

  static double Value(const Params& p, const Member& m) {
    if (const auto* d = std::get_if<double Params::*>(&m)) return p.**d;
    if (const auto* i = std::get_if<int Params::*>(&m)) return static_cast<double>(p.**i);
    return p.*std::get<bool Params::*>(m) ? 1.0 : 0.0;
  }
  static void Set(double& to, double v) { to = v; }
  static void Set(int& to, double v) { to = static_cast<int>(v); }
  static void Set(bool& to, double v) { to = v != 0.0; }

  static std::optional<std::string> Check(const OptionField& f, double v) {
    if (!std::isfinite(v)) return "is not finite";
    if (f.type == OptionType::kBoolean && v != 0.0 && v != 1.0) return "must be a boolean";
    if (f.type == OptionType::kInteger && v != std::floor(v)) return "must be an integer";
    if (!(v >= f.min && v <= f.max)) {
      return Shown(v) + " is out of range: must be in [" + Shown(f.min) + ", " + Shown(f.max) + "]" +
             (f.unit.empty() ? "" : " " + f.unit);
    }
    return std::nullopt;
  }
  static std::string Shown(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
  }
  const Entry* Find(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.field.name == name) return &e;
    return nullptr;
  }
  std::string Known() const {
    std::string s = "(";
    for (std::size_t i = 0; i < entries_.size(); ++i) s += (i ? ", " : "") + entries_[i].field.name;
    return s + ")";
  }

  std::vector<Entry> entries_;
};

}  // namespace homing::core
