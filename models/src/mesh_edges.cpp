#include "homing/models/mesh_edges.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <unordered_map>

#include "segment_grid.hpp"

namespace homing::models {
namespace {

using core::Vec3;

// Vertex indices welded by position (quantised to the tolerance).
struct CellHash {
  std::size_t operator()(const std::array<long long, 3>& k) const {
    return std::hash<long long>()(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
  }
};

std::vector<int> Weld(const TriangleMesh& m, double tolerance_m, std::vector<Vec3>& points) {
  std::unordered_map<std::array<long long, 3>, int, CellHash> index;
  index.reserve(m.vertices.size());
  std::vector<int> welded(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3 p = m.vertices[i].cast<double>();
    const std::array<long long, 3> key{std::llround(p.x() / tolerance_m), std::llround(p.y() / tolerance_m),
                                       std::llround(p.z() / tolerance_m)};
    const auto [it, inserted] = index.emplace(key, static_cast<int>(points.size()));
    if (inserted) points.push_back(p);
    welded[i] = it->second;
  }
  return welded;
}

// Chains of crease lines through vertices where exactly two meet: a closed chain of at least
// kMinCircleSegments nearly equidistant, coplanar points is a circle (a ring's rim, a dish's
// lip); straight runs of an open chain merge into one line.
constexpr int kMinCircleSegments = 8;
constexpr double kCircleRadiusTolerance = 0.03;  // of the mean radius
constexpr double kCollinearCos = 0.9986;         // 3 deg
constexpr double kAmbiguousLengthRatio = 0.8;    // of two parallel edges, "about as long"

std::vector<std::vector<int>> Chains(const LineModel& m, std::vector<bool>& closed) {
  std::vector<std::vector<int>> at(m.points.size());  // vertex -> its lines
  for (std::size_t i = 0; i < m.lines.size(); ++i)
    at[m.lines[i].p1].push_back(int(i)), at[m.lines[i].p2].push_back(int(i));
  std::vector<bool> used(m.lines.size(), false);
  std::vector<std::vector<int>> chains;  // as vertex sequences
  auto other = [&](int line, int v) { return m.lines[line].p1 == v ? m.lines[line].p2 : m.lines[line].p1; };
  auto walk = [&](int v, int line, std::vector<int>& verts) {  // from v along line, through degree-2 vertices
    while (true) {
      used[line] = true;
      v = other(line, v);
      verts.push_back(v);
      const auto& next = at[v];
      if (next.size() != 2) return;
      line = next[0] == line ? next[1] : next[0];
      if (used[line]) return;
    }
  };
  for (std::size_t i = 0; i < m.lines.size(); ++i) {
    if (used[i]) continue;
    std::vector<int> forward{m.lines[i].p1}, backward;
    walk(m.lines[i].p1, int(i), forward);
    const bool loop = forward.back() == forward.front();
    if (!loop && at[m.lines[i].p1].size() == 2) {
      const auto& two = at[m.lines[i].p1];
      const int back = two[0] == int(i) ? two[1] : two[0];
      if (!used[back]) walk(m.lines[i].p1, back, backward);
    }
    std::vector<int> verts(backward.rbegin(), backward.rend());
    verts.insert(verts.end(), forward.begin(), forward.end());
    chains.push_back(verts);
    closed.push_back(loop);
  }
  return chains;
}

bool AddIfCircle(const std::vector<Vec3>& pts, const std::vector<int>& loop, LineModel& out) {
  const int n = static_cast<int>(loop.size()) - 1;  // the first vertex repeats at the end
  if (n < kMinCircleSegments) return false;
  Vec3 c = Vec3::Zero();
  for (int i = 0; i < n; ++i) c += pts[loop[i]];
  c /= n;
  double r = 0.0;
  for (int i = 0; i < n; ++i) r += (pts[loop[i]] - c).norm();
  r /= n;
  const Vec3 across = (pts[loop[0]] - c).cross(pts[loop[n / 4]] - c);
  if (!(r > 0) || !(across.norm() > 1e-12 * r * r)) return false;  // degenerate: not a circle
  const Vec3 normal = across.normalized();
  for (int i = 0; i < n; ++i) {
    const Vec3 d = pts[loop[i]] - c;
    if (std::abs(d.norm() - r) > kCircleRadiusTolerance * r || std::abs(d.dot(normal)) > kCircleRadiusTolerance * r)
      return false;
  }
  const int b = static_cast<int>(out.points.size());
  const Vec3 u = (pts[loop[0]] - c).normalized(), v = normal.cross(u);
  out.points.push_back(c);
  out.points.push_back(c + r * u);
  out.points.push_back(c + r * v);
  out.circles.push_back({b, b + 1, b + 2, r, "crease_circle", {}});
  return true;
}

// An open chain's straight runs as single lines.
void AddRuns(const LineModel& m, const std::vector<int>& verts, LineModel& out) {
  std::size_t start = 0;
  for (std::size_t i = 1; i < verts.size(); ++i) {
    const bool last = i + 1 == verts.size();
    const bool bends =
        !last && (m.points[verts[i]] - m.points[verts[i - 1]])
                         .normalized()
                         .dot((m.points[verts[i + 1]] - m.points[verts[i]]).normalized()) < kCollinearCos;
    if (last || bends) {
      out.lines.push_back({verts[start], verts[i], "crease", {}});
      start = i;
    }
  }
}

}  // namespace

LineModel CreaseEdges(const TriangleMesh& mesh, const CreaseParams& params) {
  LineModel out;
  const std::vector<int> w = Weld(mesh, params.weld_tolerance_m, out.points);
  struct Side {
    Vec3 normal;
    int opposite;  // the face's third vertex
  };
  struct EdgeSide {
    int u, v;  // the undirected edge, u < v
    Side side;
  };
  std::vector<EdgeSide> sides;  // every face's three edges, then grouped by edge (a sort, not a map)
  sides.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const int a = w[t[0]], b = w[t[1]], c = w[t[2]];
    if (a == b || b == c || a == c) continue;  // degenerate after welding
    const Vec3 n = (out.points[b] - out.points[a]).cross(out.points[c] - out.points[a]);
    if (!(n.norm() > 0)) continue;
    for (auto [u, v, o] : {std::array{a, b, c}, {b, c, a}, {c, a, b}})
      sides.push_back({std::min(u, v), std::max(u, v), {n.normalized(), o}});
  }
  std::stable_sort(sides.begin(), sides.end(), [](const EdgeSide& x, const EdgeSide& y) {
    return std::pair{x.u, x.v} < std::pair{y.u, y.v};
  });
  const double cos_crease = std::cos(params.crease_deg * std::numbers::pi / 180.0);
  const double cos_flat = std::cos(params.contour_min_deg * std::numbers::pi / 180.0);
  for (std::size_t first = 0; first < sides.size();) {
    std::size_t last = first + 1;
    while (last < sides.size() && sides[last].u == sides[first].u && sides[last].v == sides[first].v) ++last;
    // Two faces: a crease if their normals differ by more than the angle (either winding),
    // a contour edge if they still bend (a curved surface's facets); a boundary or a seam
    // of more than two faces is always a line.
    const EdgeSide& e = sides[first];
    const double c = last - first == 2 ? std::abs(e.side.normal.dot(sides[first + 1].side.normal)) : -1.0;
    if (c < cos_crease) {
      out.lines.push_back({e.u, e.v, "crease", {}});
    } else if (params.contour_edges && c < cos_flat) {
      out.contour_edges.push_back({e.u, e.v, e.side.opposite, sides[first + 1].side.opposite, "contour"});
    }
    first = last;
  }
  LineModel merged;
  merged.points = out.points;
  merged.contour_edges = out.contour_edges;
  std::vector<bool> closed;
  const auto chains = Chains(out, closed);
  for (std::size_t i = 0; i < chains.size(); ++i) {
    if (closed[i] && AddIfCircle(out.points, chains[i], merged)) continue;
    AddRuns(out, chains[i], merged);
  }
  return merged;
}

namespace {

// Circles: dropped when their circumference projects shorter than the minimum length, or
// when a larger (or, equal, nearer the approach face +z) circle about the same axis lies
// within the separation (a ring's inner and outer rims, its top and bottom).
void PruneCircles(const LineModel& in, double min_length_m, double min_sep_m, LineModel& out) {
  std::vector<int> order;
  for (std::size_t i = 0; i < in.circles.size(); ++i)
    if (2 * std::numbers::pi * in.circles[i].radius_m >= min_length_m) order.push_back(static_cast<int>(i));
  const auto& C = in.circles;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (C[a].radius_m != C[b].radius_m) return C[a].radius_m > C[b].radius_m;
    return in.points[C[a].center].z() > in.points[C[b].center].z();
  });
  std::vector<int> kept;
  for (const int i : order) {
    const Vec3 ci = in.points[C[i].center];
    const bool shadowed = std::any_of(kept.begin(), kept.end(), [&](int k) {
      const Vec3 d = ci - in.points[C[k].center];
      return std::hypot(d.norm(), C[k].radius_m - C[i].radius_m) < min_sep_m;
    });
    if (shadowed) continue;
    kept.push_back(i);
    const int b = static_cast<int>(out.points.size());
    for (const int p : {C[i].center, C[i].p1, C[i].p2}) out.points.push_back(in.points[p]);
    out.circles.push_back({b, b + 1, b + 2, C[i].radius_m, C[i].name, {}});
  }
}

double LineLength(const LineModel& m, int line) {
  return (m.points[m.lines[line].p2] - m.points[m.lines[line].p1]).norm();
}

// Union-find root with path halving.
int Root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Whether line j lies on line i's carrier within lateral_m and its span is within gap_m of i's.
bool Joinable(const LineModel& m, const ModelLine& i, const ModelLine& j, double lateral_m, double gap_m) {
  const Vec3 a = m.points[i.p1], d = m.points[i.p2] - a;
  const double length = d.norm();
  const Vec3 u = d / length, e = m.points[j.p2] - m.points[j.p1];
  if (std::abs(u.dot(e.normalized())) < kCollinearCos) return false;
  const Vec3 q1 = m.points[j.p1] - a, q2 = m.points[j.p2] - a;
  if ((q1 - q1.dot(u) * u).norm() > lateral_m || (q2 - q2.dot(u) * u).norm() > lateral_m) return false;
  const double lo = std::min(q1.dot(u), q2.dot(u)), hi = std::max(q1.dot(u), q2.dot(u));
  return std::max(lo - length, -hi) <= gap_m;
}

// Collinear pieces become one line (a solar wing's panels across their gaps): the pieces
// on one carrier (within lateral_m) whose gaps are under gap_m, spanning them all along the
// longest piece. A hand-made far model draws a wing so; in pieces, each loses its ends
// (no sites near a corner) and the wing's sites go to the smaller parts.
// The cell size of a grid whose Near() finds what lies within `reach_m`: the segments are
// sampled every half cell, so a cell of 2.5 reach keeps a pair's nearest samples under a cell
// apart; coarse enough that the model's extent spans at most 4096 cells.
double GridCell(const LineModel& m, double reach_m) {
  reach_m *= 2.5;
  core::Vec3 lo = core::Vec3::Constant(1e300), hi = core::Vec3::Constant(-1e300);
  for (const Vec3& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double extent = m.points.empty() ? 0.0 : (hi - lo).maxCoeff();
  return std::max({reach_m, extent / 4096.0, 1e-9});
}

LineModel JoinCollinear(const LineModel& in, double lateral_m, double gap_m) {
  const int n = static_cast<int>(in.lines.size());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  // Joinable pieces come within gap_m (and lateral_m) of each other: neighbours in the grid.
  SegmentGrid grid(GridCell(in, gap_m + lateral_m), 2 * in.lines.size());
  for (int i = 0; i < n; ++i) grid.Insert(i, in.points[in.lines[i].p1], in.points[in.lines[i].p2]);
  std::vector<int> seen_by(n, -1);  // the last i that looked at j
  for (int i = 0; i < n; ++i) {
    grid.NearSegment(in.points[in.lines[i].p1], in.points[in.lines[i].p2], [&](int j) {
      if (j <= i || seen_by[j] == i || Root(parent, i) == Root(parent, j)) return;
      seen_by[j] = i;
      if (Joinable(in, in.lines[i], in.lines[j], lateral_m, gap_m)) parent[Root(parent, j)] = Root(parent, i);
    });
  }
  // Groups in the order of their first piece (a union's root depends on the search order).
  std::map<int, std::vector<int>> by_root;
  for (int i = 0; i < n; ++i) by_root[Root(parent, i)].push_back(i);
  std::vector<std::vector<int>> groups;
  for (auto& [root, members] : by_root) groups.push_back(std::move(members));
  std::sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
  LineModel out = in;
  out.lines.clear();
  for (const auto& members : groups) {
    const int longest = *std::max_element(members.begin(), members.end(),
                                          [&](int a, int b) { return LineLength(in, a) < LineLength(in, b); });
    if (members.size() == 1) {
      out.lines.push_back(in.lines[longest]);
      continue;
    }
    const Vec3 a = in.points[in.lines[longest].p1], u = (in.points[in.lines[longest].p2] - a).normalized();
    double lo = 0, hi = 0;
    for (const int k : members) {
      for (const int v : {in.lines[k].p1, in.lines[k].p2}) {
        const double s = (in.points[v] - a).dot(u);
        lo = std::min(lo, s), hi = std::max(hi, s);
      }
    }
    const int p = static_cast<int>(out.points.size());
    out.points.push_back(a + lo * u);
    out.points.push_back(a + hi * u);
    out.lines.push_back({p, p + 1, in.lines[longest].name, {}});
  }
  return out;
}

// The lines a band resolves, of `order` (longest first): an edge whose middle lies beside a
// longer near-parallel one closer than the separation is dropped. Seen along the approach axis
// (+z) closer than same_m, the two are one image edge (a plate's two faces) and the longer
// stays; farther, and about as long (a panel gap's two sides), they are two image edges either
// moving edge may take, and both go.
std::vector<int> ResolvableLines(const LineModel& in, const std::vector<int>& order, double min_sep_m, double same_m,
                                 double cos_parallel) {
  std::vector<int> kept;
  std::vector<bool> ambiguous;  // per kept line
  // A shadowing kept edge passes within min_sep_m of the middle: a neighbour in the grid.
  SegmentGrid grid(GridCell(in, min_sep_m), 2 * order.size());
  std::vector<int> near;
  for (const int i : order) {
    const Vec3 a = in.points[in.lines[i].p1], b = in.points[in.lines[i].p2], d = (b - a).normalized();
    const Vec3 mid = 0.5 * (a + b);
    bool shadowed = false;
    near.clear();  // kept indices, in the order they were kept (as a scan of all would meet them)
    grid.Near(mid, [&](int j) { near.push_back(j); });
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (const int j : near) {
      const int k = kept[j];
      const Vec3 ka = in.points[in.lines[k].p1], kb = in.points[in.lines[k].p2], kd = (kb - ka).normalized();
      if (std::abs(d.dot(kd)) < cos_parallel) continue;
      const double s = (mid - ka).dot(kd);
      if (s < 0 || s > (kb - ka).norm()) continue;  // its middle is not alongside the kept edge
      const Vec3 separation = mid - ka - s * kd;
      if (separation.norm() >= min_sep_m) continue;
      shadowed = true;
      // As seen along the approach axis (+z): a plate's faces overlap, a gap's sides do not.
      const double apparent = separation.head<2>().norm();
      if (apparent >= same_m && LineLength(in, i) >= kAmbiguousLengthRatio * LineLength(in, k)) ambiguous[j] = true;
      break;
    }
    if (shadowed) continue;
    grid.Insert(static_cast<int>(kept.size()), a, b);
    kept.push_back(i);
    ambiguous.push_back(false);
  }
  std::vector<int> lines;
  for (std::size_t j = 0; j < kept.size(); ++j)
    if (!ambiguous[j]) lines.push_back(kept[j]);
  return lines;
}

}  // namespace

LineModel PruneForDistance(const LineModel& unjoined, const DetailParams& p) {
  const double m_per_px = p.distance_m / p.focal_px;
  const double min_length_m = p.min_length_px * m_per_px, min_sep_m = p.min_separation_px * m_per_px;
  const double cos_parallel = std::cos(p.parallel_deg * std::numbers::pi / 180.0);
  const LineModel in = JoinCollinear(unjoined, p.join_lateral_px * m_per_px, min_length_m);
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
  out.points = in.points;
  for (const int i : ResolvableLines(in, order, min_sep_m, p.same_edge_px * m_per_px, cos_parallel))
    out.lines.push_back(in.lines[i]);
  PruneCircles(in, min_length_m, min_sep_m, out);
  // Contour edges: the short facets of a small curve are below the band's detail.
  for (const ModelContourEdge& e : in.contour_edges)
    if ((in.points[e.p2] - in.points[e.p1]).norm() >= min_length_m) out.contour_edges.push_back(e);
  return out;
}

}  // namespace homing::models
