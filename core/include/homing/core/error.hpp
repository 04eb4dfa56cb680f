#pragma once
// The error a run returns to its caller: what kind of failure it is and where. The CLI
// maps the kind to its exit code in one place (app/main.cpp); readers of user input say
// where with an InputError (file, line, column, field).
#include <filesystem>
#include <string>

#include "homing/core/input_error.hpp"

namespace homing::core {

enum class ErrorKind {
  kBadInput,     // a scenario, camera, model or pose file (or a config) is malformed or out of range
  kUnreachable,  // the inputs are well formed but the goal cannot be reached (e.g. out of the arm's reach)
  kIo,           // an output (file, video) could not be written, or an input could not be read
  kInterrupted,  // a stop request (Ctrl-C) ended it before it had anything to write
  kInternal,     // a bug
};
std::string_view ToString(ErrorKind kind);

struct Error {
  ErrorKind kind = ErrorKind::kInternal;
  InputError where;  // file, line, column, field (those known) and the message

  static Error BadInput(InputError where) { return {ErrorKind::kBadInput, std::move(where)}; }
  static Error BadInput(std::string message) { return {ErrorKind::kBadInput, {{}, 0, 0, "", std::move(message)}}; }
  static Error Unreachable(std::string message) {
    return {ErrorKind::kUnreachable, {{}, 0, 0, "", std::move(message)}};
  }
  static Error Io(std::string message, std::filesystem::path file = {}) {
    return {ErrorKind::kIo, {std::move(file), 0, 0, "", std::move(message)}};
  }
  static Error Interrupted(std::string message) {
    return {ErrorKind::kInterrupted, {{}, 0, 0, "", std::move(message)}};
  }
  static Error Internal(std::string message) { return {ErrorKind::kInternal, {{}, 0, 0, "", std::move(message)}}; }

  const std::string& message() const { return where.message; }
  // "file:line:col: field: message", or the message alone where nothing more is known.
  std::string ToString() const;
};

}  // namespace homing::core
