#include "homing/models/mesh_edges.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include "collinear.hpp"
#include "flat_index.hpp"

namespace homing::models {
namespace {

using core::Vec3;

// Vertex indices welded by position (quantised to the tolerance).
std::vector<int> Weld(const TriangleMesh& m, double tolerance_m, std::vector<Vec3>& points) {
  FlatIndex<std::array<long long, 3>> index(m.vertices.size() / 4);  // grows as needed
  std::vector<int> welded(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3 p = m.vertices[i].cast<double>();
    const std::array<long long, 3> key{std::llround(p.x() / tolerance_m), std::llround(p.y() / tolerance_m),
                                       std::llround(p.z() / tolerance_m)};
    const auto [id, inserted] = index.Emplace(key, static_cast<int>(points.size()));
    if (inserted) points.push_back(p);
    welded[i] = id;
  }
  return welded;
}

// Chains of crease lines through vertices where exactly two meet: a closed chain of at least
// kMinCircleSegments nearly equidistant, coplanar points is a circle (a ring's rim, a dish's
// lip); straight runs of an open chain merge into one line.
constexpr int kMinCircleSegments = 8;
constexpr double kCircleRadiusTolerance = 0.03;  // of the mean radius

// Calls chain(verts, closed) for each chain of lines through degree-2 vertices, as a vertex
// sequence (a closed one repeats its first vertex at the end); verts is reused between calls.
template <typename Chain>
void ForEachChain(const LineModel& m, Chain chain) {
  const int nv = static_cast<int>(m.points.size()), nl = static_cast<int>(m.lines.size());
  std::vector<int> start(nv + 1, 0), at(2 * nl);  // vertex -> its lines: at[start[v] .. start[v + 1])
  for (const ModelLine& l : m.lines) ++start[l.p1 + 1], ++start[l.p2 + 1];
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < nl; ++i) at[fill[m.lines[i].p1]++] = i, at[fill[m.lines[i].p2]++] = i;
  auto degree = [&](int v) { return start[v + 1] - start[v]; };
  std::vector<bool> used(nl, false);
  auto other = [&](int line, int v) { return m.lines[line].p1 == v ? m.lines[line].p2 : m.lines[line].p1; };
  auto walk = [&](int v, int line, std::vector<int>& verts) {  // from v along line, through degree-2 vertices
    while (true) {
      used[line] = true;
      v = other(line, v);
      verts.push_back(v);
      if (degree(v) != 2) return;
      line = at[start[v]] == line ? at[start[v] + 1] : at[start[v]];
      if (used[line]) return;
    }
  };
  std::vector<int> forward, backward, verts;
  for (int i = 0; i < nl; ++i) {
    if (used[i]) continue;
    const int v0 = m.lines[i].p1;
    forward.assign(1, v0), backward.clear();
    walk(v0, i, forward);
    const bool loop = forward.back() == forward.front();
    if (!loop && degree(v0) == 2) {
      const int back = at[start[v0]] == i ? at[start[v0] + 1] : at[start[v0]];
      if (!used[back]) walk(v0, back, backward);
    }
    verts.assign(backward.rbegin(), backward.rend());
    verts.insert(verts.end(), forward.begin(), forward.end());
    chain(verts, loop);
  }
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
void AddRuns(const std::vector<Vec3>& P, const std::vector<int>& verts, LineModel& out) {
  std::size_t start = 0;
  for (std::size_t i = 1; i < verts.size(); ++i) {
    const bool last = i + 1 == verts.size();
    const bool bends =
        !last &&
        (P[verts[i]] - P[verts[i - 1]]).normalized().dot((P[verts[i + 1]] - P[verts[i]]).normalized()) < kCollinearCos;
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
  struct EdgeSide {
    int u, v;      // the undirected edge, u < v
    int face;      // into normals
    int opposite;  // the face's third vertex
  };
  std::vector<Vec3> normals;    // per non-degenerate face
  std::vector<EdgeSide> sides;  // every face's three edges, then grouped by edge (a sort, not a map)
  normals.reserve(mesh.triangles.size());
  sides.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const int a = w[t[0]], b = w[t[1]], c = w[t[2]];
    if (a == b || b == c || a == c) continue;  // degenerate after welding
    const Vec3 n = (out.points[b] - out.points[a]).cross(out.points[c] - out.points[a]);
    if (!(n.norm() > 0)) continue;
    const int face = static_cast<int>(normals.size());
    normals.push_back(n.normalized());
    for (auto [u, v, o] : {std::array{a, b, c}, {b, c, a}, {c, a, b}})
      sides.push_back({std::min(u, v), std::max(u, v), face, o});
  }
  // Grouped by edge in (u, v) order: a counting sort by u, then each u's few sides by v
  // (stable: of two faces, the first in the file first).
  const int nv = static_cast<int>(out.points.size());
  std::vector<int> start(nv + 1, 0), order(sides.size());
  for (const EdgeSide& e : sides) ++start[e.u + 1];
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < sides.size(); ++i) order[fill[sides[i].u]++] = static_cast<int>(i);
  for (int u = 0; u < nv; ++u)
    std::stable_sort(order.begin() + start[u], order.begin() + start[u + 1],
                     [&](int x, int y) { return sides[x].v < sides[y].v; });
  const double cos_crease = std::cos(params.crease_deg * std::numbers::pi / 180.0);
  const double cos_flat = std::cos(params.contour_min_deg * std::numbers::pi / 180.0);
  for (std::size_t first = 0; first < order.size();) {
    const EdgeSide& e = sides[order[first]];
    std::size_t last = first + 1;
    while (last < order.size() && sides[order[last]].u == e.u && sides[order[last]].v == e.v) ++last;
    // Two faces: a crease if their normals differ by more than the angle (either winding),
    // a contour edge if they still bend (a curved surface's facets); a boundary or a seam
    // of more than two faces is always a line.
    const EdgeSide* second = last - first == 2 ? &sides[order[first + 1]] : nullptr;
    const double c = second ? std::abs(normals[e.face].dot(normals[second->face])) : -1.0;
    if (c < cos_crease) {
      out.lines.push_back({e.u, e.v, "crease", {}});
    } else if (params.contour_edges && c < cos_flat) {
      out.contour_edges.push_back({e.u, e.v, e.opposite, second->opposite, "contour"});
    }
    first = last;
  }
  LineModel merged;  // the chains' lines and circles, on the same points
  merged.contour_edges = std::move(out.contour_edges);
  merged.points = out.points;
  ForEachChain(out, [&](const std::vector<int>& verts, bool closed) {
    if (closed && AddIfCircle(out.points, verts, merged)) return;
    AddRuns(out.points, verts, merged);
  });
  return merged;
}

}  // namespace homing::models
