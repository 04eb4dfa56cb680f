#pragma once
// Seed 004 Table I's line-model bands for the model tracker.
#include <vector>

#include "homing/models/line_model.hpp"
#include "homing/tracker/model_level.hpp"

namespace homing::tracker::edge {

// C1: one detailed model, R 6, S 5, K 30. C2: far model above 0.43 m (R 6, S 10, K 5),
// near model below (R 11, S 8, K 5). Edges only.
std::vector<ModelLevel> PresetC1(const models::LineModel& detailed);
std::vector<ModelLevel> PresetC2(const models::LineModel& far, const models::LineModel& near,
                                 double switch_distance_m = 0.43);

}  // namespace homing::tracker::edge
