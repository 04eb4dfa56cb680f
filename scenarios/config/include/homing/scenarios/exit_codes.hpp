#pragma once
// The `homing` tool's exit codes (documented in the README), and the one map from an
// error's kind to its code.
#include "homing/core/error.hpp"

namespace homing::scenarios {

enum ExitCode : int {
  kExitOk = 0,             // the job ran and met its goal
  kExitGoalNotMet = 1,     // the job ran, outputs are written, but it did not converge / reach the goal
  kExitUsage = 2,          // bad command line
  kExitBadInput = 3,       // a scenario, camera or model file is malformed (message names file:line:field)
  kExitOutputFailed = 4,   // results could not be written
  kExitInternal = 5,       // a bug: an unexpected exception
  kExitInterrupted = 130,  // Ctrl-C / SIGTERM: what was done is written, marked "interrupted" (128 + SIGINT)
};

constexpr ExitCode ExitCodeFor(core::ErrorKind kind) {
  switch (kind) {
    case core::ErrorKind::kBadInput:
      return kExitBadInput;
    case core::ErrorKind::kUnreachable:
      return kExitGoalNotMet;
    case core::ErrorKind::kIo:
      return kExitOutputFailed;
    case core::ErrorKind::kInterrupted:
      return kExitInterrupted;
    case core::ErrorKind::kInternal:
      break;
  }
  return kExitInternal;
}

}  // namespace homing::scenarios
