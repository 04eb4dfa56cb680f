#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, builds test/package/consumer against it
# with find_package(homing), and runs it.
# Usage: run.sh BUILD_DIR SOURCE_DIR [CXX_FLAGS [LINKER_FLAGS [BUILD_TYPE]]] (the build's own, so a
# sanitizer build links its consumer with the same runtime).
set -euo pipefail
build="$1"; source="$2"; cxx_flags="${3:-}"; link_flags="${4:-}"; build_type="${5:-Release}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/test/package/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
