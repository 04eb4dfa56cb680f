#pragma once
// `homing bench startcheck`: the start check's two rates on generated satellites
// (models/satellite_generator.hpp), each under its own random sun along seed 004's nominal
// approach: at the true pose, how often a start is accepted (at every distance of the
// approach), and from wrong poses (5-30 deg and 5-20 % off), how often a wrong lock is
// rejected; and from near starts (realistic.yaml's 2 % / 3 deg, drawn per start), how often
// the first frame's acquisition reaches the truth. Seeds from 1000 on are the test split;
// the tracker is configured as every rendezvous kind configures it for a generated satellite.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>

#include "homing/core/error.hpp"

namespace homing::bench {

struct StartCheckBenchOptions {
  std::uint64_t first_seed = 1000;  // the test split
  int satellites = 100;
  int views = 8;           // poses along the approach, first frame to last
  int wrong_per_view = 4;  // wrong starts per view
  int near_per_view = 2;   // starts 2 % / 3 deg off per view
  // Rendered through realistic.yaml's lens and blur (distortion the tracker is told,
  // defocus, motion blur; no calibration error): the check as that camera meets it.
  bool realistic_lens = false;
};

std::expected<std::string, core::Error> RunStartCheckBench(const std::filesystem::path& out_dir,
                                                           const StartCheckBenchOptions& options = {});

}  // namespace homing::bench
