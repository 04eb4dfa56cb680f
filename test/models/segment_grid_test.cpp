// The pair searches' grid against all pairs: every segment that comes within reach of a
// point or of another segment is among those the grid visits.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "../../models/src/segment_grid.hpp"

namespace homing::models {
namespace {

using core::Vec3;

double PointSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - a - t * d).norm();
}

// The distance from a point moving along a-b to segment c-d is convex in its parameter.
double SegmentSegment(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  double lo = 0, hi = 1;
  for (int k = 0; k < 50; ++k) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (PointSegment(a + m1 * (b - a), c, d) < PointSegment(a + m2 * (b - a), c, d)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return PointSegment(a + lo * (b - a), c, d);
}

struct Case {
  double reach_m, max_length_m;
};

class SegmentGridTest : public ::testing::TestWithParam<Case> {};

TEST_P(SegmentGridTest, VisitsEverySegmentWithinReach) {
  const Case c = GetParam();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> box(0.0, 0.3), unit(-1.0, 1.0), length(0.0, c.max_length_m);
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  std::vector<std::pair<Vec3, Vec3>> segments;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 a(box(rng), box(rng), box(rng));
    const Vec3 b = a + length(rng) * Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    segments.push_back({a, b});
    lo = lo.cwiseMin(a).cwiseMin(b), hi = hi.cwiseMax(a).cwiseMax(b);
  }
  SegmentGrid grid(c.reach_m, lo, hi, segments.size());
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) grid.Insert(i, segments[i].first, segments[i].second);
  int within = 0;
  std::uniform_int_distribution<int> pick(0, static_cast<int>(segments.size()) - 1);
  std::uniform_real_distribution<double> along01(0.0, 1.0);
  for (int q = 0; q < 4000; ++q) {  // points within reach of a segment, where a miss would be
    const auto& [a, b] = segments[pick(rng)];
    const Vec3 p =
        a + along01(rng) * (b - a) + along01(rng) * c.reach_m * Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    std::set<int> near;
    grid.Near(p, [&](int j) { near.insert(j); });
    for (int j = 0; j < static_cast<int>(segments.size()); ++j) {
      if (PointSegment(p, segments[j].first, segments[j].second) < c.reach_m) {
        EXPECT_TRUE(near.count(j)) << "point " << q << ", segment " << j;
        ++within;
      }
    }
  }
  for (int q = 0; q < 100; ++q) {  // the segments themselves
    const auto& [a, b] = segments[q];
    std::set<int> along, later;
    grid.NearSegment(a, b, [&](int j) { along.insert(j); });
    grid.NearSegment(
        a, b, [&](int j) { later.insert(j); }, q);  // inserted in id order: those above q
    EXPECT_TRUE(later.empty() || *later.begin() > q);
    for (int j = 0; j < static_cast<int>(segments.size()); ++j)
      if (SegmentSegment(a, b, segments[j].first, segments[j].second) < c.reach_m) {
        EXPECT_TRUE(along.count(j)) << "segment " << q << ", segment " << j;
        if (j > q) {
          EXPECT_TRUE(later.count(j)) << "segment " << q << ", later segment " << j;
        }
      }
  }
  EXPECT_GE(within, 4000);  // every query meets a segment within reach
}

INSTANTIATE_TEST_SUITE_P(Reaches, SegmentGridTest,
                         ::testing::Values(Case{0.005, 0.02},   // short edges
                                           Case{0.005, 0.3},    // long edges: sampled queries
                                           Case{0.0001, 0.05},  // cells coarser than the reach (8 a segment)
                                           Case{0.02, 0.1}));

}  // namespace
}  // namespace homing::models
