#pragma once
// `homing bench rbf`: seed 003's RBF tracker against OpenCV's KCF (contrib tracking) on
// the same 320x240 frames: two recorded nn_tracker drives to the rock (hard ground and the
// sandy slope, steered by HVMean), each feature replayed through homing's tracker (HV,
// HVMean, HVMeanGradient; the frame reduced by its own D0 / D*) and through KCF at its
// defaults and at the sweep's most accurate setting (its box size and learning rate; KCF
// has no scale input and gets the full frames). One core; an update's time is the least
// of `repeats` replays of the same frame (the trackers are deterministic); errors are
// against the features' true projections (scoring only).
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

struct RbfBenchOptions {
  int repeats = 5;
  double wrong_px = 5.0;  // a feature this far from its true projection is wrong
};

std::expected<std::string, core::Error> RunRbfBench(const std::filesystem::path& out_dir,
                                                    const RbfBenchOptions& options = {});

}  // namespace homing::bench
