#!/usr/bin/env bash
# Builds the fuzz targets (clang 16, test/fuzz/CMakeLists.txt) and runs each for a bounded
# time from the corpus in the repo (read-only seeds; new inputs go to a work copy).
# Fails on any crash, hang (a 10 s input), leak, out-of-memory (2 GB) or sanitizer report;
# the input that did it is kept in BUILD/artifacts/ and becomes a regression test.
#   test/fuzz/run.sh [SECONDS_EACH=60] [BUILD_DIR=build-fuzz]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${1:-60}"
build="${2:-build-fuzz}"
# Unity batches of six sources, as the main build (a third less build time here).
cmake -S test/fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-16 -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=6 >/dev/null
cmake --build "$build"
mkdir -p "$build/artifacts"
status=0
for target in cao:cao_fuzz scenario:scenario_yaml_fuzz camera:camera_fuzz pose:pose_fuzz; do
  corpus="${target%%:*}"
  fuzzer="${target##*:}"
  work="$build/corpus-work/$corpus"
  mkdir -p "$work"
  echo "== $fuzzer: $seconds s from test/fuzz/corpus/$corpus"
  if ! ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 "$build/$fuzzer" "$work" "test/fuzz/corpus/$corpus" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -artifact_prefix="$build/artifacts/$fuzzer-" -print_final_stats=1 >"$build/$fuzzer.log" 2>&1; then
    echo "FAIL: $fuzzer found a problem (see $build/$fuzzer.log and $build/artifacts/)"
    tail -30 "$build/$fuzzer.log"
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$build/$fuzzer.log" | tail -2
  fi
done
exit "$status"
