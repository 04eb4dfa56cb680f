#pragma once
// A uniform grid of 3-D segments, for the pair searches of mesh_edges.cpp: two segments that
// come within `reach` of each other share a cell or neighbouring ones, so each search looks
// at its neighbourhood instead of every segment (near-linear where all pairs would be
// quadratic on a CAD export's 10^5-10^6 edges). The cells are one dense array over the
// model's box (at most 8 a segment and kMaxCells, coarser cells where the box would need
// more), each the head of a list of its segments: a probe is an array read, not a hash lookup.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "homing/core/types.hpp"

namespace homing::models {

class SegmentGrid {
 public:
  static constexpr long long kMaxCells = 1LL << 23;  // 32 MB of list heads

  // Over the box lo-hi (every segment lies in it) for about `segments` of them; cells of at
  // least 2.5 reach_m.
  SegmentGrid(double reach_m, const core::Vec3& lo, const core::Vec3& hi, std::size_t segments) : lo_(lo) {
    const long long max_cells = std::clamp<long long>(8 * static_cast<long long>(segments), 4096, kMaxCells);
    core::Vec3 extent = (hi - lo).cwiseMax(core::Vec3::Zero());
    if (!extent.allFinite()) extent.setZero();
    cell_m_ = std::isfinite(reach_m) ? std::max(2.5 * reach_m, 1e-12) : 1.0;
    auto cells = [&] {  // in double: a tiny cell over a large box would overflow an integer
      double n = 1.0;
      for (int k = 0; k < 3; ++k) n *= 1.0 + std::floor(extent[k] / cell_m_);
      return n;
    };
    while (cells() > static_cast<double>(max_cells)) cell_m_ *= 1.25;
    for (int k = 0; k < 3; ++k) dims_[k] = 1 + static_cast<long long>(extent[k] / cell_m_);
    // A segment within reach of p has a sample (every half cell) within this of p: the
    // nearest sample is at most a quarter cell along it from its nearest point.
    query_m_ = std::hypot(reach_m, cell_m_ / 4.0);
    head_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), -1);
  }

  // The segment's cells: sampled every half cell from a to b (each cell once).
  void Insert(int id, const core::Vec3& a, const core::Vec3& b) {
    const int steps = 1 + static_cast<int>(2.0 * (b - a).norm() / cell_m_);
    const std::size_t first = entries_.size();
    for (int s = 0; s <= steps; ++s) {
      const long long cell = Index(Key(a + (b - a) * (static_cast<double>(s) / steps)));
      if (std::any_of(entries_.begin() + first, entries_.end(), [&](const Entry& e) { return e.cell == cell; }))
        continue;
      entries_.push_back({id, head_[cell], cell});
      head_[cell] = static_cast<int>(entries_.size()) - 1;
    }
  }

  // Every segment that may come within reach of p (each once per cell it is in: the caller
  // tolerates or filters repeats): the cells that meet the box p +- query (at most 2 a side).
  template <typename Visit>
  void Near(const core::Vec3& p, Visit visit) const {
    VisitBox(p, p, query_m_, visit);
  }

  // Near() along the segment a-b: the cells of its box grown by the query distance, or for
  // a long segment, boxes about samples every half cell. Only ids above `above`: a cell lists
  // its segments latest first, so where they were inserted in increasing id order its walk
  // stops at the first id at or below it (a pair search over i < j halves its work so).
  template <typename Visit>
  void NearSegment(const core::Vec3& a, const core::Vec3& b, Visit visit, int above = -1) const {
    if (VisitBox(a.cwiseMin(b), a.cwiseMax(b), query_m_, visit, 125, above)) return;
    const int steps = 1 + static_cast<int>(2.0 * (b - a).norm() / cell_m_);
    for (int s = 0; s <= steps; ++s) {
      const core::Vec3 p = a + (b - a) * (static_cast<double>(s) / steps);
      VisitBox(p, p, query_m_ + cell_m_ / 4.0, visit, 1LL << 62, above);  // a-b is a quarter cell from a sample
    }
  }

 private:
  using CellKey = std::array<long long, 3>;
  struct Entry {
    int id, next;  // next: the cell's next entry, -1 at its end
    long long cell;
  };

  // Visits the cells meeting [lo - grow, hi + grow] (ids above `above`, in insertion order
  // reversed until the first that is not); false (nothing visited) if they are more than max_cells.
  template <typename Visit>
  bool VisitBox(const core::Vec3& lo, const core::Vec3& hi, double grow, Visit& visit, long long max_cells = 1LL << 62,
                int above = -1) const {
    const CellKey c0 = Key(lo - core::Vec3::Constant(grow)), c1 = Key(hi + core::Vec3::Constant(grow));
    if ((c1[0] - c0[0] + 1) * (c1[1] - c0[1] + 1) * (c1[2] - c0[2] + 1) > max_cells) return false;
    for (long long x = c0[0]; x <= c1[0]; ++x)
      for (long long y = c0[1]; y <= c1[1]; ++y)
        for (long long z = c0[2]; z <= c1[2]; ++z)
          for (int e = head_[Index({x, y, z})]; e >= 0 && entries_[e].id > above; e = entries_[e].next)
            visit(entries_[e].id);
    return true;
  }

  // Clamped to the box: what lies outside it is nearest its border cells.
  CellKey Key(const core::Vec3& p) const {
    CellKey k;
    for (int a = 0; a < 3; ++a)
      k[a] = std::clamp(static_cast<long long>(std::floor((p[a] - lo_[a]) / cell_m_)), 0LL, dims_[a] - 1);
    return k;
  }
  long long Index(const CellKey& k) const { return (k[0] * dims_[1] + k[1]) * dims_[2] + k[2]; }

  core::Vec3 lo_;
  double cell_m_ = 0.0, query_m_ = 0.0;
  std::array<long long, 3> dims_{1, 1, 1};
  std::vector<int> head_;  // per cell: its last entry, -1: empty
  std::vector<Entry> entries_;
};

}  // namespace homing::models
