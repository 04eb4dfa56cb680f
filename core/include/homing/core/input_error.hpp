#pragma once
// The error every reader of user input returns: which file, where in it, which field,
// and what is wrong. Line and column are 1-based; 0 means unknown.
#include <filesystem>
#include <string>
#include <string_view>

namespace homing::core {

struct InputError {
  std::filesystem::path file;
  int line = 0;
  int column = 0;
  std::string field;    // e.g. "camera_matrix", "steps[3].range_m"
  std::string message;  // what is wrong, with the offending value

  // "file:line:col: field: message" (parts that are unknown are left out).
  std::string ToString() const;
};

// A field's error before its place in a file is known: what a configuration's Validate()
// returns, which the reader of the file then places (YamlFields::ErrorAtField).
inline InputError FieldError(std::string field, std::string message) {
  return InputError{{}, 0, 0, std::move(field), std::move(message)};
}
// The same error one level down: Within("initial_error", {"rotation_deg", ...}) is
// {"initial_error.rotation_deg", ...}.
InputError Within(std::string_view parent, InputError error);

// A piece of user input as an error message quotes it: control characters escaped
// (\n, \t, \xNN), at most max_chars of it (then "... (N bytes)"), so that a 10 MB token or
// a terminal escape never reaches the terminal raw.
std::string ShownInput(std::string_view text, std::size_t max_chars = 60);

}  // namespace homing::core
