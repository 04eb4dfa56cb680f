#pragma once
// One band of the model tracker: a line model, the camera-target distances it is used in,
// its moving-edge parameters (seed 004 Table I gives S, R and K per model) and the names
// of the modalities its pose update uses (built from the registry, modality_registry.hpp).
#include <string>
#include <vector>

#include "homing/models/line_model.hpp"
#include "homing/tracker/edge/edge_params.hpp"

namespace homing::tracker {

struct ModelLevel {
  std::string name;
  models::LineModel model;
  double min_distance_m = 0.0;  // used while min <= camera-target distance < max
  double max_distance_m = 1e9;
  edge::EdgeTrackerParams params;  // S, R, K and the moving-edge test
  std::vector<std::string> modalities{"edge"};
};

}  // namespace homing::tracker
