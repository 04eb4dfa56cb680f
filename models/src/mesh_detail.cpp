// PruneForDistance (mesh_edges.hpp): the detail a distance band resolves, on the crease
// edges CreaseEdges found.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>

#include "collinear.hpp"
#include "homing/models/mesh_edges.hpp"
#include "segment_grid.hpp"

namespace homing::models {
namespace {

using core::Vec3;

constexpr double kAmbiguousLengthRatio = 0.8;  // of two parallel edges, "about as long"

// A band's line before it is kept: a crease line, or collinear ones joined (then new points).
struct JoinedLine {
  int p1, p2;
  int source;   // the crease line it is (or the longest of those it joins)
  bool joined;  // new points spanning several
};

struct JoinedModel {
  std::vector<Vec3> points;  // the creases' points, then the joins' new ones
  std::vector<JoinedLine> lines;
};

// Circles: dropped when their circumference projects shorter than the minimum length, or
// when a larger (or, equal, nearer the approach face +z) circle about the same axis lies
// within the separation (a ring's inner and outer rims, its top and bottom).
// out.points holds the circles' points (the band's model before its circles are added).
void PruneCircles(const std::vector<ModelCircle>& C, double min_length_m, double min_sep_m, LineModel& out) {
  const std::vector<Vec3>& P = out.points;
  std::vector<int> order;
  for (std::size_t i = 0; i < C.size(); ++i)
    if (2 * std::numbers::pi * C[i].radius_m >= min_length_m) order.push_back(static_cast<int>(i));
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (C[a].radius_m != C[b].radius_m) return C[a].radius_m > C[b].radius_m;
    return P[C[a].center].z() > P[C[b].center].z();
  });
  std::vector<int> kept;
  for (const int i : order) {
    const Vec3 ci = P[C[i].center];
    const bool shadowed = std::any_of(kept.begin(), kept.end(), [&](int k) {
      const Vec3 d = ci - P[C[k].center];
      return std::hypot(d.norm(), C[k].radius_m - C[i].radius_m) < min_sep_m;
    });
    if (shadowed) continue;
    kept.push_back(i);
    const int b = static_cast<int>(out.points.size());
    const std::array<Vec3, 3> three{P[C[i].center], P[C[i].p1], P[C[i].p2]};  // copies: the pushes move P
    for (const Vec3& p : three) out.points.push_back(p);
    out.circles.push_back({b, b + 1, b + 2, C[i].radius_m, C[i].name, {}});
  }
}

template <typename Model>
double LineLength(const Model& m, int line) {
  return (m.points[m.lines[line].p2] - m.points[m.lines[line].p1]).norm();
}

// Union-find root with path halving.
int Root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// A line's unit direction and length, computed once for the pair searches.
struct Carrier {
  Vec3 u;
  double length;
};

template <typename Model>
std::vector<Carrier> Carriers(const Model& m) {
  std::vector<Carrier> c(m.lines.size());
  for (std::size_t i = 0; i < m.lines.size(); ++i) {
    const Vec3 d = m.points[m.lines[i].p2] - m.points[m.lines[i].p1];
    c[i] = {d.normalized(), d.norm()};
  }
  return c;
}

// Whether line j lies on line i's carrier within lateral_m and its span is within gap_m of i's.
bool Joinable(const LineModel& m, const std::vector<Carrier>& c, int i, int j, double lateral_m, double gap_m) {
  const Vec3& u = c[i].u;
  if (std::abs(u.dot(c[j].u)) < kCollinearCos) return false;
  const Vec3 a = m.points[m.lines[i].p1];
  const Vec3 q1 = m.points[m.lines[j].p1] - a, q2 = m.points[m.lines[j].p2] - a;
  if ((q1 - q1.dot(u) * u).norm() > lateral_m || (q2 - q2.dot(u) * u).norm() > lateral_m) return false;
  const double lo = std::min(q1.dot(u), q2.dot(u)), hi = std::max(q1.dot(u), q2.dot(u));
  return std::max(lo - c[i].length, -hi) <= gap_m;
}

// A grid of the model's segments, within reach_m of each other (its box: all the points).
template <typename Model>
SegmentGrid GridOver(const Model& m, double reach_m, std::size_t segments) {
  core::Vec3 lo = core::Vec3::Zero(), hi = core::Vec3::Zero();
  if (!m.points.empty()) lo = hi = m.points.front();
  for (const Vec3& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return SegmentGrid(reach_m, lo, hi, segments);
}

// The union-find's groups in the order of their first piece (a union's root depends on the
// search order), each group's members in index order.
struct Groups {
  std::vector<int> start, members;  // group g: members[start[g] .. start[g + 1])
  int count() const { return static_cast<int>(start.size()) - 1; }
  std::span<const int> Members(int g) const { return {members.data() + start[g], members.data() + start[g + 1]}; }
};

Groups GroupsOf(std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> group_of(n, -1), group(n);  // group_of: by root
  int count = 0;
  for (int i = 0; i < n; ++i) {
    int& g = group_of[Root(parent, i)];
    if (g < 0) g = count++;
    group[i] = g;
  }
  Groups out{std::vector<int>(count + 1, 0), std::vector<int>(n)};
  for (int i = 0; i < n; ++i) ++out.start[group[i] + 1];
  for (int g = 0; g < count; ++g) out.start[g + 1] += out.start[g];
  std::vector<int> fill(out.start.begin(), out.start.end() - 1);
  for (int i = 0; i < n; ++i) out.members[fill[group[i]]++] = i;
  return out;
}

// Collinear pieces become one line (a solar wing's panels across their gaps): the pieces
// on one carrier (within lateral_m) whose gaps are under gap_m, spanning them all along the
// longest piece. A hand-made far model draws a wing so; in pieces, each loses its ends
// (no sites near a corner) and the wing's sites go to the smaller parts.
JoinedModel JoinCollinear(const LineModel& in, double lateral_m, double gap_m) {
  const int n = static_cast<int>(in.lines.size());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  // Joinable pieces come within gap_m (and lateral_m) of each other: neighbours in the grid.
  SegmentGrid grid = GridOver(in, gap_m + lateral_m, in.lines.size());
  for (int i = 0; i < n; ++i) grid.Insert(i, in.points[in.lines[i].p1], in.points[in.lines[i].p2]);
  std::vector<int> seen_by(n, -1);  // the last i that looked at j
  const std::vector<Carrier> carriers = Carriers(in);
  for (int i = 0; i < n; ++i) {
    const Vec3& u = carriers[i].u;
    grid.NearSegment(
        in.points[in.lines[i].p1], in.points[in.lines[i].p2],
        [&](int j) {
          // Not parallel rejects most candidates: tested first, on the carriers alone.
          if (std::abs(u.dot(carriers[j].u)) < kCollinearCos || seen_by[j] == i) return;
          seen_by[j] = i;
          if (Root(parent, i) == Root(parent, j)) return;
          if (Joinable(in, carriers, i, j, lateral_m, gap_m)) parent[Root(parent, j)] = Root(parent, i);
        },
        i);  // the pairs j > i
  }
  const Groups groups = GroupsOf(parent);
  JoinedModel out;
  out.points = in.points;
  out.lines.reserve(groups.count());
  for (int g = 0; g < groups.count(); ++g) {
    const std::span<const int> group_members = groups.Members(g);
    const int longest = *std::max_element(group_members.begin(), group_members.end(),
                                          [&](int a, int b) { return carriers[a].length < carriers[b].length; });
    if (group_members.size() == 1) {
      out.lines.push_back({in.lines[longest].p1, in.lines[longest].p2, longest, false});
      continue;
    }
    const Vec3 a = in.points[in.lines[longest].p1], u = (in.points[in.lines[longest].p2] - a).normalized();
    double lo = 0, hi = 0;
    for (const int k : group_members) {
      for (const int v : {in.lines[k].p1, in.lines[k].p2}) {
        const double s = (in.points[v] - a).dot(u);
        lo = std::min(lo, s), hi = std::max(hi, s);
      }
    }
    const int p = static_cast<int>(out.points.size());
    out.points.push_back(a + lo * u);
    out.points.push_back(a + hi * u);
    out.lines.push_back({p, p + 1, longest, true});
  }
  return out;
}

// The lines a band resolves, of `order` (longest first): an edge whose middle lies beside a
// longer near-parallel one closer than the separation is dropped. Seen along the approach axis
// (+z) closer than same_m, the two are one image edge (a plate's two faces) and the longer
// stays; farther, and about as long (a panel gap's two sides), they are two image edges either
// moving edge may take, and both go.
std::vector<int> ResolvableLines(const JoinedModel& in, const std::vector<int>& order, double min_sep_m, double same_m,
                                 double cos_parallel) {
  struct Kept {
    Vec3 a, u;  // an end and the direction
    double length;
  };
  std::vector<int> kept;
  std::vector<Kept> kept_line;  // per kept line, what the search reads (one place in memory)
  std::vector<bool> ambiguous;  // per kept line
  // A shadowing kept edge passes within min_sep_m of the middle: a neighbour in the grid.
  SegmentGrid grid = GridOver(in, min_sep_m, order.size());
  for (const int i : order) {
    const Vec3 a = in.points[in.lines[i].p1], b = in.points[in.lines[i].p2], d = (b - a).normalized();
    const Vec3 mid = 0.5 * (a + b);
    // The first kept edge (in the order they were kept) that shadows this one's middle.
    int first = -1;
    Vec3 first_separation;
    grid.Near(mid, [&](int j) {
      if (first >= 0 && j >= first) return;
      const Kept& k = kept_line[j];
      if (std::abs(d.dot(k.u)) < cos_parallel) return;
      const double s = (mid - k.a).dot(k.u);
      if (s < 0 || s > k.length) return;  // its middle is not alongside the kept edge
      const Vec3 separation = mid - k.a - s * k.u;
      if (separation.norm() >= min_sep_m) return;
      first = j, first_separation = separation;
    });
    if (first >= 0) {
      // As seen along the approach axis (+z): a plate's faces overlap, a gap's sides do not.
      const double apparent = first_separation.head<2>().norm();
      if (apparent >= same_m && (b - a).norm() >= kAmbiguousLengthRatio * kept_line[first].length)
        ambiguous[first] = true;
      continue;
    }
    grid.Insert(static_cast<int>(kept.size()), a, b);
    kept.push_back(i);
    kept_line.push_back({a, d, (b - a).norm()});
    ambiguous.push_back(false);
  }
  std::vector<int> lines;
  for (std::size_t j = 0; j < kept.size(); ++j)
    if (!ambiguous[j]) lines.push_back(kept[j]);
  return lines;
}

// The model on the points its elements use (a band keeps a fraction of a large mesh's
// edges; every tracker level copies its model), in their order.
LineModel Compacted(LineModel m) {
  std::vector<int> index(m.points.size(), -1);
  auto use = [&](int& p) { index[p] = 0; };
  auto each_point = [&](auto&& f) {
    for (ModelLine& l : m.lines) f(l.p1), f(l.p2);
    for (ModelFace& face : m.faces)
      for (int& q : face.points) f(q);
    for (ModelCylinder& c : m.cylinders) f(c.p1), f(c.p2);
    for (ModelCircle& c : m.circles) f(c.center), f(c.p1), f(c.p2);
    for (ModelContourEdge& e : m.contour_edges) f(e.p1), f(e.p2), f(e.q1), f(e.q2);
  };
  each_point(use);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (index[i] == 0) index[i] = static_cast<int>(points.size()), points.push_back(m.points[i]);
  each_point([&](int& p) { p = index[p]; });
  m.points = std::move(points);
  return m;
}

}  // namespace

LineModel PruneForDistance(const LineModel& unjoined, const DetailParams& p) {
  const double m_per_px = p.distance_m / p.focal_px;
  const double min_length_m = p.min_length_px * m_per_px, min_sep_m = p.min_separation_px * m_per_px;
  const double cos_parallel = std::cos(p.parallel_deg * std::numbers::pi / 180.0);
  JoinedModel in = JoinCollinear(unjoined, p.join_lateral_px * m_per_px, min_length_m);
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(in.lines.size()); ++i)
    if (LineLength(in, i) >= min_length_m) order.push_back(i);
  // Longest first; of equal lengths (a plate's two faces), the one nearer the approach face
  // +z, as for circles (the face a chaser sees).
  std::vector<std::pair<long long, double>> key(in.lines.size());
  for (const int i : order)
    key[i] = {std::llround(LineLength(in, i) * 1e6), in.points[in.lines[i].p1].z() + in.points[in.lines[i].p2].z()};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key[a] > key[b]; });
  LineModel out;
  const std::vector<int> resolvable = ResolvableLines(in, order, min_sep_m, p.same_edge_px * m_per_px, cos_parallel);
  out.lines.reserve(resolvable.size());
  for (const int i : resolvable) {
    const JoinedLine& l = in.lines[i];
    const ModelLine& source = unjoined.lines[l.source];
    out.lines.push_back(l.joined ? ModelLine{l.p1, l.p2, source.name, {}} : source);
  }
  // Contour edges: the short facets of a small curve are below the band's detail.
  for (const ModelContourEdge& e : unjoined.contour_edges)
    if ((in.points[e.p2] - in.points[e.p1]).norm() >= min_length_m) out.contour_edges.push_back(e);
  out.points = std::move(in.points);
  PruneCircles(unjoined.circles, min_length_m, min_sep_m, out);
  return Compacted(std::move(out));
}

}  // namespace homing::models
