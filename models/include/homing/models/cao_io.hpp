#pragma once
// ViSP's .cao line-model format: "V1" (or "V2", whose points carry two extra image
// coordinates), optional `load("file.cao", t=[x;y;z], tu=[a;b;c])` includes (tu in rad,
// or with a deg/rad suffix; paths relative to the including file), then counted blocks:
// points, lines, faces from lines, faces from points, cylinders, circles. Lines, faces,
// cylinders and circles may end with name=..., useLod=..., minLineLengthThreshold=...,
// minPolygonAreaThreshold=...; text after a record's numbers and lines starting with '#'
// are comments. One record per line, as in all of ViSP's models.
#include <expected>
#include <filesystem>
#include <string>
#include <string_view>

#include "homing/core/input_error.hpp"
#include "homing/models/line_model.hpp"

namespace homing::models {

// Reads a .cao file and its includes into one model in the top file's frame. Errors
// name the file (the included one, if that is where it is), line, column and field.
std::expected<LineModel, core::InputError> ReadCao(const std::filesystem::path& path);
// Parses .cao text; `name` is used in errors and to resolve includes.
std::expected<LineModel, core::InputError> ParseCao(std::string_view text, const std::filesystem::path& name);

// V1 text: points, standalone lines, faces from points, cylinders, circles (a mesh-derived
// model's contour edges have no .cao element and are not written).
std::string FormatCao(const LineModel& model);
std::expected<void, std::string> WriteCao(const std::filesystem::path& path, const LineModel& model);

}  // namespace homing::models
