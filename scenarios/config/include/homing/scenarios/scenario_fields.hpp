#pragma once
// Field readers the scenario kinds share: seeds, the rendered camera's imperfections,
// initial errors and coarse priors, the tracker's options and modalities, the renderer's
// settings, lighting schedules.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "homing/core/option_table.hpp"
#include "homing/core/pose_perturbation.hpp"
#include "homing/scenarios/imperfect_camera.hpp"
#include "homing/scenarios/tracker_health_options.hpp"
#include "homing/scenarios/yaml_fields.hpp"
#include "homing/sim/lighting.hpp"
#include "homing/tracker/modality_registry.hpp"

namespace homing::scenarios {

// Fields several kinds share.
std::expected<void, core::InputError> ReadSeed(const YamlFields& root, std::uint64_t& seed);

std::filesystem::path Resolve(const YamlFields& f, const std::string& value);

// render.distortion: {k1, k2, p1, p2, k3}, the blur fields, and the root's
// calibration_error: {focal_pct, principal_point_px: [dx, dy], k1_pct}.
std::expected<void, core::InputError> ReadImperfectCamera(const YamlFields& root, const YamlFields& render,
                                                          ImperfectCamera& c);

std::expected<void, core::InputError> ReadCoarsePrior(const YamlFields& initial_error,
                                                      std::optional<core::CoarsePrior>& prior);

// initial_error: {translation_pct, rotation_deg, seed}: the first pose given to the tracker;
// more_keys: the kind's own fields there (read by the kind).
std::expected<void, core::InputError> ReadInitialError(const YamlFields& root, core::InitialPoseError& e,
                                                       const std::vector<std::string>& more_keys = {});

// A map of declared fields (core::OptionTable::Fields): unknown keys rejected, each read
// with its range; `values` gets the fields the file sets to other than their defaults.
std::expected<void, core::InputError> ReadOptionFields(const YamlFields& f,
                                                       const std::vector<core::OptionField>& fields,
                                                       core::OptionValues& values);

// tracker.<modality>: each registered modality's own fields, with the ranges it declares.
std::expected<void, core::InputError> ReadModalityOptions(const YamlFields& tracker,
                                                          const tracker::ModalityEntry& entry,
                                                          core::OptionValues& values);

// tracker: {constant_velocity, pyramid_levels[, modalities, <modality>: {...} for each
// registered one][, the health's fields (tracker_health_options.hpp)]}.
std::expected<void, core::InputError> ReadLargeMotionOptions(
    const YamlFields& root, bool& constant_velocity, int& pyramid_levels,
    std::vector<std::string>* modalities = nullptr,
    std::map<std::string, core::OptionValues, std::less<>>* options = nullptr, TrackerHealthOptions* health = nullptr);

// The optional blocks of a rendezvous kind's target (Kind::optional_yaml): a mesh with its
// materials and bands, a generated satellite; and of its light: a lighting schedule.
inline const std::vector<std::string> kRendezvousTargetOptionalYaml{
    "target:\n"
    "  mesh: satellite.obj\n"
    "  materials: {solar_cells: solar}\n"
    "  models:\n"
    "    - {name: far, min_distance_m: 0.43}\n",
    "target:\n"
    "  generate: {seed: 1000}\n"};
inline const std::vector<std::string> kRendezvousOptionalYaml{
    kRendezvousTargetOptionalYaml[0], kRendezvousTargetOptionalYaml[1],
    "lighting:\n"
    "  - {at_s: 0, ambient: 0.03, sun_direction: [0.35, 0.25, 0.9], sun_irradiance: 1.0}\n"};

// render: {supersampling, read_noise_electrons, shot_noise[, mli_roughness][, distortion,
// defocus_sigma_px, motion_blur_px, motion_blur_angle_deg]}.
std::expected<void, core::InputError> ReadRender(const YamlFields& root, int& supersampling,
                                                 double& read_noise_electrons, bool& shot_noise, double* mli_roughness,
                                                 ImperfectCamera* imperfect = nullptr);

std::expected<void, core::InputError> ParseLighting(const YamlFields& root, sim::LightingSchedule& schedule);

}  // namespace homing::scenarios
