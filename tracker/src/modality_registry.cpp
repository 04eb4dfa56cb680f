#include "homing/tracker/modality_registry.hpp"

#include <cstdio>
#include <cstdlib>

namespace homing::tracker {

#define HOMING_MODALITY(ns, entry) \
  namespace ns {                   \
  ModalityEntry entry();           \
  }
#include "modality_list.inc"
#undef HOMING_MODALITY

ModalityRegistry& ModalityRegistry::Global() {
  static ModalityRegistry registry = [] {
    ModalityRegistry r;
#define HOMING_MODALITY(ns, entry) (void)r.Add(ns::entry());
#include "modality_list.inc"
#undef HOMING_MODALITY
    return r;
  }();
  return registry;
}

std::expected<void, std::string> ModalityRegistry::Add(ModalityEntry entry) {
  if (entry.name.empty() || !entry.make) return std::unexpected(std::string("a modality needs a name and a factory"));
  if (Find(entry.name) != nullptr) return std::unexpected("modality '" + entry.name + "' is registered twice");
  entries_.push_back(std::move(entry));
  return {};
}

const ModalityEntry* ModalityRegistry::Find(std::string_view name) const {
  for (const ModalityEntry& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

std::vector<std::string> ModalityRegistry::Names() const {
  std::vector<std::string> out;
  for (const ModalityEntry& e : entries_) out.push_back(e.name);
  return out;
}

std::string ModalityRegistry::NameList() const {
  std::string s;
  for (const ModalityEntry& e : entries_) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

ModalityRegistrar::ModalityRegistrar(ModalityEntry entry) {
  // A static object's registration cannot return an error: a duplicate name is a build
  // mistake, reported before main runs.
  if (auto ok = ModalityRegistry::Global().Add(std::move(entry)); !ok) {
    std::fprintf(stderr, "homing: %s\n", ok.error().c_str());
    std::abort();
  }
}

}  // namespace homing::tracker
