#pragma once
// Modalities by name. Each modality's folder declares one entry (its name, its
// user-settable fields and a factory); the registry is the only place the model tracker
// (model_tracker.hpp) and the scenario readers learn which modalities exist. Built-in
// entries are added on first use (modality_registry.cpp, one line each); code linked into
// an executable (a test, a user's own modality) adds its own with a ModalityRegistrar.
#include <expected>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "homing/core/camera.hpp"
#include "homing/core/input_error.hpp"
#include "homing/core/option_table.hpp"
#include "homing/models/ray_scene.hpp"
#include "homing/tracker/modality.hpp"
#include "homing/tracker/model_level.hpp"

namespace homing::tracker {

// What a modality of one band is built from.
struct ModalityBuild {
  const ModelLevel& level;            // the band: its line model, distances and edge parameters
  const core::Camera& camera;         // the tracker's camera (full resolution)
  const models::RayScene* scene;      // the target's mesh in the object frame, or nullptr
  int search_pyramid_levels = 0;      // extra levels of the per-frame coarse-to-fine search (seed 004 Table II)
  const core::OptionValues& options;  // the user's values of the entry's fields
};

using ModalityFactory = std::function<std::expected<std::unique_ptr<Modality>, core::InputError>(const ModalityBuild&)>;

struct ModalityEntry {
  std::string name;  // as scenario files and ModelLevel::modalities spell it
  std::string summary;
  std::vector<core::OptionField> fields;  // read from `tracker.<name>` in scenario files
  ModalityFactory make;
};

class ModalityRegistry {
 public:
  // The process's registry, with the built-in modalities.
  static ModalityRegistry& Global();

  // Adds an entry; a name already taken is an error.
  std::expected<void, std::string> Add(ModalityEntry entry);
  const ModalityEntry* Find(std::string_view name) const;
  std::vector<std::string> Names() const;
  // "edge, klt": for messages.
  std::string NameList() const;

 private:
  std::vector<ModalityEntry> entries_;
};

// Registers an entry from a static object: `const ModalityRegistrar kRegistrar{MyEntry()};`
// in a source linked into the executable.
struct ModalityRegistrar {
  explicit ModalityRegistrar(ModalityEntry entry);
};

}  // namespace homing::tracker
