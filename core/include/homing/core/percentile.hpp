#pragma once
// The one percentile rule of every summary, bench and campaign table: the nearest rank.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

namespace homing::core {

// The smallest value with at least p % of the values at or under it. sorted: ascending, not
// empty.
inline double NearestRankPercentile(std::span<const double> sorted, double p) {
  const std::size_t rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

}  // namespace homing::core
