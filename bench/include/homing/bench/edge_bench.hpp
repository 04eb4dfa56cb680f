#pragma once
// `homing bench edge`: homing's edge tracker against ViSP's vpMbGenericTracker (EDGE
// features, scan-line visibility) on the very same rendered frames of the nominal
// open-loop approach (scenarios/rendezvous/nominal.yaml's trajectory), from the same
// initial pose, with the same .cao models and C2's model switch at 0.43 m for both.
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

struct EdgeBenchOptions {
  int max_frames = 0;  // 0: the whole approach (1804 frames at 15 Hz)
  int stride = 1;      // every stride-th frame (larger inter-frame motion)
  // The tuned ViSP peer (`peer_tuned`): its moving-edge likelihood threshold
  // (vpMe::setThreshold, not normalised in 3.5), mask size and scan-line visibility; the
  // defaults are the best of a sweep on these frames (bench/README.md), seed 004 Table I's
  // R, S and K per level. `peer_default` runs ViSP 3.5's own defaults beside it.
  double peer_me_threshold = 2000.0;
  int peer_mask_size = 3;
  bool peer_scanline = true;
};

// Writes out_dir/bench.json (and the .cao files given to ViSP) and returns the JSON text.
std::expected<std::string, core::Error> RunEdgeBench(const std::filesystem::path& out_dir,
                                                     const EdgeBenchOptions& options = {});

}  // namespace homing::bench
