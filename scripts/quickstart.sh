#!/usr/bin/env bash
# One command from a fresh Debian bookworm machine (as root) to a result:
#   scripts/quickstart.sh run    install what is missing, build, run the main job (built-in default)
#   scripts/quickstart.sh test   install what is missing, build, run the whole test suite (ctest)
# Extra arguments after `run` go to `homing run` (e.g. a scenario file and --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-}"
case "$mode" in
  run|test) shift ;;
  *) echo "usage: $0 run [homing run args...] | test" >&2; exit 2 ;;
esac

if [ "$mode" = run ]; then
  # The tool alone: the suite's packages and targets come with `test`, which reuses this build.
  scripts/install-deps.sh --tool
  cmake --preset release -DHOMING_BUILD_TESTS=OFF >/dev/null
  cmake --build --preset release --target homing
  exec build/bin/homing run "$@"
else
  scripts/install-deps.sh
  cmake --preset release -DHOMING_BUILD_TESTS=ON >/dev/null
  cmake --build --preset release
  exec ctest --preset release
fi
