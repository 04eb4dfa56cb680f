#pragma once
// `homing bench vtt`: the rover tracker's cost on rendered 1024x768 navcam pairs of the
// Mars-yard rock, one core: a whole tracking update (template warp, coarse-to-fine NCC
// over the 161x161 window, point stereo) and homing's NCC alone against OpenCV's
// cv::matchTemplate (TM_CCOEFF_NORMED) over the same full window, the peer, with the
// same template on the same image; same_peak says whether both found the same pixel.
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

struct VttBenchOptions {
  int repetitions = 200;  // timed runs per measurement (median)
  int targets = 12;       // template positions on the rock
};

std::expected<std::string, core::Error> RunVttBench(const std::filesystem::path& out_dir,
                                                    const VttBenchOptions& options = {});

}  // namespace homing::bench
