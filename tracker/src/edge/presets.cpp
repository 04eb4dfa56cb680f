#include "homing/tracker/edge/presets.hpp"

namespace homing::tracker::edge {

std::vector<ModelLevel> PresetC1(const models::LineModel& detailed) {
  ModelLevel l{"detailed", detailed, 0.0, 1e9, {}};
  l.params.search_range_px = 6;
  l.params.sample_step_px = 5.0;
  l.params.max_iterations = 30;
  return {l};
}

std::vector<ModelLevel> PresetC2(const models::LineModel& far, const models::LineModel& near,
                                 double switch_distance_m) {
  ModelLevel f{"far", far, switch_distance_m, 1e9, {}};
  f.params.search_range_px = 6;
  f.params.sample_step_px = 10.0;
  f.params.max_iterations = 5;
  ModelLevel n{"near", near, 0.0, switch_distance_m, {}};
  n.params.search_range_px = 11;
  n.params.sample_step_px = 8.0;
  n.params.max_iterations = 5;
  return {f, n};
}

}  // namespace homing::tracker::edge
