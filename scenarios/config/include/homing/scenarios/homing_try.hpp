#pragma once
// HOMING_TRY(expr): return the error of an std::expected-returning call, else go on
// (for the scenario-file parsers' long runs of field reads).
#define HOMING_TRY(expr)                                              \
  do {                                                                \
    if (auto _ok = (expr); !_ok) return std::unexpected(_ok.error()); \
  } while (0)
