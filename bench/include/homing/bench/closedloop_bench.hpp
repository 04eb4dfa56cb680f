#pragma once
// `homing bench closedloop`: frames per second of wall time of a whole closed-loop
// rendezvous (render, track, servo, arm), the built-in strong-light run cut to its first
// `seconds` of simulated time, against the 30 frames/s a campaign needs and the 15 Hz the
// loop runs at in simulated time (the real-time ratio).
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

std::expected<std::string, core::Error> RunClosedLoopBench(const std::filesystem::path& out_dir, double seconds = 60.0);

}  // namespace homing::bench
