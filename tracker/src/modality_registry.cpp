#include "homing/tracker/modality_registry.hpp"

#include <cstdio>
#include <cstdlib>

#include "homing/tracker/edge/edge_pyramid_modality.hpp"
#include "homing/tracker/klt/klt_modality.hpp"

namespace homing::tracker {

ModalityRegistry& ModalityRegistry::Global() {
  static ModalityRegistry registry = [] {
    ModalityRegistry r;
    // The built-in modalities, one line each (docs/extending.md).
    (void)r.Add(edge::EdgeModalityEntry());
    (void)r.Add(klt::KltModalityEntry());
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
