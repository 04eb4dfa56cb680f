#include <fmt/format.h>

#include "homing/scenarios/kind.hpp"

namespace homing::scenarios {

namespace kinds {
#define HOMING_KIND(entry) Kind entry();
#include "kind_list.inc"
#undef HOMING_KIND
}  // namespace kinds

const KindRegistry& KindRegistry::Global() {
  static const KindRegistry registry = [] {
    KindRegistry r;
#define HOMING_KIND(entry) r.kinds_.push_back(kinds::entry());
#include "kind_list.inc"
#undef HOMING_KIND
    return r;
  }();
  return registry;
}

const Kind* KindRegistry::Find(std::string_view name) const {
  for (const Kind& k : kinds_)
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> KindRegistry::Names() const {
  std::vector<std::string> out;
  for (const Kind& k : kinds_) out.push_back(k.name);
  return out;
}

std::string KindRegistry::NameList() const {
  std::string s;
  for (const Kind& k : kinds_) s += (s.empty() ? "" : ", ") + k.name;
  return s;
}

std::expected<KindOutcome, core::Error> RunKind(const Scenario& scenario, const RunContext& context) {
  const Kind* kind = KindRegistry::Global().Find(scenario.kind());
  if (kind == nullptr) return std::unexpected(core::Error::Internal(fmt::format("no kind '{}'", scenario.kind())));
  return kind->run(scenario, context);
}

}  // namespace homing::scenarios
