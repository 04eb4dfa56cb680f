#pragma once
// One line-model band of a rendezvous target, as a scenario file gives it (`target.models`,
// a sequence's `models`): a ViSP .cao file or the mesh's own edges, the distances it is
// used in, seed 004 Table I's S, R and K, and its modalities. The target turns the bands
// into the model tracker's levels (target.hpp: ReadModelLevels).
#include <filesystem>
#include <string>
#include <vector>

namespace homing::scenarios {

struct ModelBand {
  std::filesystem::path cao;  // empty in a target's band: the edges are derived from its mesh
  std::string name;           // default: the file's stem
  double min_distance_m = 0.0, max_distance_m = 1e9;
  double sample_step_px = 5.0;                  // S
  int search_range_px = 6;                      // R
  int max_iterations = 30;                      // K
  std::vector<std::string> modalities{"edge"};  // modalities: [edge, klt] (registry names)
  // A band without .cao: crease edges above crease_deg, the detail for detail_distance_m
  // (0: the band's far end, or twice its near end when open), shorter than min_edge_px dropped.
  double crease_deg = 30.0;
  double detail_distance_m = 0.0;
  double min_edge_px = 4.0;
};

}  // namespace homing::scenarios
