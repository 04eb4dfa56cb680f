#pragma once
// `homing bench render`: the renderer's frame cost against raw Embree primary-ray
// throughput on the same scene, in the same process (the ceiling it is compared to).
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

struct RenderBenchOptions {
  int frames = 30;          // timed frames per measurement (after 3 warm-up frames)
  double distance_m = 1.0;  // camera to mock-up centre
};

// Writes out_dir/bench.json and returns its text.
std::expected<std::string, core::Error> RunRenderBench(const std::filesystem::path& out_dir,
                                                       const RenderBenchOptions& options = {});

}  // namespace homing::bench
