#pragma once
// Checks of the files a parsed scenario names, which kinds share (Kind::check_files): each
// problem is one error, at the referenced file's own line where it has one, else at the
// scenario's field that names the file.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "homing/core/camera.hpp"
#include "homing/core/input_error.hpp"
#include "homing/scenarios/model_band.hpp"
#include "homing/scenarios/target.hpp"
#include "homing/scenarios/yaml_fields.hpp"

namespace homing::scenarios {

using InputErrors = std::vector<core::InputError>;

// An error at the scenario's field, the referenced file's problem as the message.
void AtField(const YamlFields& root, const std::string& field, const std::string& message, InputErrors& out);
// Each band's .cao (bands derived from the mesh name none), kept in the band once read.
void CheckBands(std::vector<ModelBand>& bands, InputErrors& out);
// A mesh target's mesh and bands (the built-in mock-up names no file), kept once read.
void CheckTarget(const YamlFields& root, TargetSpec& target, InputErrors& out);
// The camera file at `field`; the camera when it reads.
std::optional<core::Camera> CheckCamera(const YamlFields& root, const std::string& field,
                                        const std::filesystem::path& file, InputErrors& out);
// Each image reads and, with a camera, is its size; the first five problems, then a count.
void CheckImages(const YamlFields& root, const std::string& field, const std::vector<std::filesystem::path>& files,
                 const std::optional<core::Camera>& camera, InputErrors& out);

}  // namespace homing::scenarios
