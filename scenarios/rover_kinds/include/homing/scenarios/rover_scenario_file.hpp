#pragma once
// `kind: rover`, `kind: rover_slopes`, `kind: rover_drive`, `kind: rover_images` and `kind: vo_images` scenario files
// (the kind's parser reads through it).
#include <expected>

#include "homing/core/input_error.hpp"
#include "homing/scenarios/rover.hpp"
#include "homing/scenarios/rover_drive.hpp"
#include "homing/scenarios/rover_images.hpp"
#include "homing/scenarios/rover_slopes.hpp"
#include "homing/scenarios/vo_images.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

std::expected<RoverConfig, core::InputError> ParseRover(const YamlFields& root);
std::expected<RoverSlopesConfig, core::InputError> ParseRoverSlopes(const YamlFields& root);
std::expected<RoverDriveConfig, core::InputError> ParseRoverDrive(const YamlFields& root);
std::expected<RoverImagesConfig, core::InputError> ParseRoverImages(const YamlFields& root);
std::expected<VoImagesConfig, core::InputError> ParseVoImages(const YamlFields& root);
// world: {...}, the rover world of the rover kinds and nn_tracker.
std::expected<void, core::InputError> ReadRoverWorld(const YamlFields& root, sim::RoverWorldParams& world);
// trackers: [...], the rover trackers' configurations (rover kinds, rover_images); without
// the list, `defaults`, read as default items (so that they print with their fields).
std::expected<void, core::InputError> ReadTrackers(const YamlFields& root, std::vector<RoverTrackerConfig>& out,
                                                   const std::vector<RoverTrackerConfig>& defaults);
// vo: {...}, the visual odometry's settings of the rover kinds and vo_images.
std::expected<void, core::InputError> ReadVoParams(const YamlFields& root, tracker::vo::VoParams& params);

}  // namespace homing::scenarios
