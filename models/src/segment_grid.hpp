#pragma once
// A uniform hash grid of 3-D segments, for the pair searches of mesh_edges.cpp: two
// segments that come within the cell size of each other share a cell or neighbouring
// ones, so each search looks at its neighbourhood instead of every segment (n log n-like
// where all pairs would be quadratic on a CAD export's 10^5 edges).
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "homing/core/types.hpp"

namespace homing::models {

class SegmentGrid {
 public:
  explicit SegmentGrid(double cell_m, std::size_t expected_cells = 0) : cell_m_(cell_m) {
    cells_.reserve(expected_cells);
  }

  // The segment's cells: sampled every half cell from a to b.
  void Insert(int id, const core::Vec3& a, const core::Vec3& b) {
    const int steps = 1 + static_cast<int>(2.0 * (b - a).norm() / cell_m_);
    std::int64_t last = 0;
    for (int s = 0; s <= steps; ++s) {
      const std::int64_t key = Key(a + (b - a) * (static_cast<double>(s) / steps));
      if (s > 0 && key == last) continue;
      auto& list = cells_[key];
      if (list.empty() || list.back() != id) list.push_back(id);
      last = key;
    }
  }

  // Every segment in the 27 cells about p (each once per call of `visit`, maybe repeated
  // across cells: the caller tolerates or filters repeats).
  template <typename Visit>
  void Near(const core::Vec3& p, Visit visit) const {
    const long long x = Cell(p.x()), y = Cell(p.y()), z = Cell(p.z());
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(Pack(x + dx, y + dy, z + dz));
          if (it == cells_.end()) continue;
          for (const int id : it->second) visit(id);
        }
  }

  // Near() along the segment a-b: every cell of its box grown by one, or for a long
  // segment, about samples every half cell.
  template <typename Visit>
  void NearSegment(const core::Vec3& a, const core::Vec3& b, Visit visit) const {
    const core::Vec3 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    const long long x0 = Cell(lo.x()) - 1, y0 = Cell(lo.y()) - 1, z0 = Cell(lo.z()) - 1;
    const long long x1 = Cell(hi.x()) + 1, y1 = Cell(hi.y()) + 1, z1 = Cell(hi.z()) + 1;
    if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) <= 125) {
      for (long long x = x0; x <= x1; ++x)
        for (long long y = y0; y <= y1; ++y)
          for (long long z = z0; z <= z1; ++z) {
            const auto it = cells_.find(Pack(x, y, z));
            if (it == cells_.end()) continue;
            for (const int id : it->second) visit(id);
          }
      return;
    }
    const int steps = 1 + static_cast<int>(2.0 * (b - a).norm() / cell_m_);
    for (int s = 0; s <= steps; ++s) Near(a + (b - a) * (static_cast<double>(s) / steps), visit);
  }

 private:
  long long Cell(double v) const { return static_cast<long long>(std::floor(v / cell_m_)); }
  static std::int64_t Pack(long long x, long long y, long long z) {
    constexpr long long kMask = (1 << 21) - 1;  // 21 bits a coordinate: 2 million cells across
    return ((x & kMask) << 42) | ((y & kMask) << 21) | (z & kMask);
  }
  std::int64_t Key(const core::Vec3& p) const { return Pack(Cell(p.x()), Cell(p.y()), Cell(p.z())); }

  double cell_m_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

}  // namespace homing::models
