// Line models from a mesh alone: creases, boundaries and circles found on known
// shapes, and the detail a distance band can resolve.
#include <gtest/gtest.h>

#include <cmath>

#include "homing/core/so3.hpp"
#include "homing/models/mesh_edges.hpp"
#include "homing/models/mesh_primitives.hpp"
#include "homing/models/satellite.hpp"

namespace homing::models {
namespace {

using core::SE3;
using core::Vec3;

double TotalLength(const LineModel& m) {
  double sum = 0.0;
  for (const auto& l : m.lines) sum += (m.points[l.p2] - m.points[l.p1]).norm();
  return sum;
}

// A box: its twelve edges (the faces' diagonals are flat, not creases), 12 x 4 sides' length.
TEST(MeshEdges, ABoxHasItsTwelveEdges) {
  TriangleMesh box;
  AddBox(box, SE3(), Vec3(0.1, 0.2, 0.3), "white", "box");
  const LineModel m = CreaseEdges(box);
  EXPECT_EQ(m.lines.size(), 12u);
  EXPECT_TRUE(m.circles.empty());
  EXPECT_NEAR(TotalLength(m), 4 * (0.2 + 0.4 + 0.6), 1e-6);  // float vertices
}

// A ring (a tube of 48 facets): its four rims as circles with the tube's radii; its walls'
// facets meet at 7.5 deg, no crease.
TEST(MeshEdges, ARingsRimsAreCircles) {
  TriangleMesh ring;
  AddRing(ring, SE3(), 0.010, 0.0125, 0.005, 48, "metal", "ring");
  const LineModel m = CreaseEdges(ring);
  EXPECT_TRUE(m.lines.empty());
  ASSERT_EQ(m.circles.size(), 4u);
  int inner = 0, outer = 0;
  for (const auto& c : m.circles) {
    // A 48-gon's vertices lie on the radius; the fitted circle's radius is their mean distance.
    inner += std::abs(c.radius_m - 0.010) < 1e-6 ? 1 : 0;
    outer += std::abs(c.radius_m - 0.0125) < 1e-6 ? 1 : 0;
  }
  EXPECT_EQ(inner, 2);
  EXPECT_EQ(outer, 2);
  EXPECT_EQ(m.contour_edges.size(), 96u);  // each wall's 48 smooth edges: its silhouette candidates
}

// The silhouette at a pose: of a 48-facet cylinder's 48 smooth side edges, the two where the
// surface turns away from the eye, each within half a facet (3.75 deg) of the analytic
// tangent's azimuth; a box (creases and flat diagonals only) has none.
TEST(MeshEdges, ACylindersContourEdgesAreOnItsSilhouetteFromTheEye) {
  TriangleMesh cylinder;
  AddCylinderBetween(cylinder, Vec3(0, 0, 0), Vec3(0, 0, 0.1), 0.02, 48, "white", "tank");
  const LineModel m = CreaseEdges(cylinder);
  ASSERT_EQ(m.contour_edges.size(), 48u);
  EXPECT_EQ(m.circles.size(), 2u);
  const Vec3 eye(0.3, 0.1, 0.05);
  const double rho = std::hypot(eye.x(), eye.y());
  const double tangent_a = std::atan2(eye.y(), eye.x()) + std::acos(0.02 / rho);
  const double tangent_b = std::atan2(eye.y(), eye.x()) - std::acos(0.02 / rho);
  int on = 0;
  for (const auto& e : m.contour_edges) {
    const auto& P = m.points;
    if (!OnSilhouette(P[e.p1], P[e.p2], P[e.q1], P[e.q2], eye)) continue;
    ++on;
    const double az = std::atan2(P[e.p1].y(), P[e.p1].x());
    const double off = std::min(std::abs(std::remainder(az - tangent_a, 2 * M_PI)),
                                std::abs(std::remainder(az - tangent_b, 2 * M_PI)));
    EXPECT_LT(off * 180 / M_PI, 3.76) << az;
  }
  EXPECT_EQ(on, 2);
  TriangleMesh box;
  AddBox(box, SE3(), Vec3(0.1, 0.2, 0.3), "white", "box");
  EXPECT_TRUE(CreaseEdges(box).contour_edges.empty());
  CreaseParams off;
  off.contour_edges = false;
  EXPECT_TRUE(CreaseEdges(cylinder, off).contour_edges.empty());
}

// Detail by distance: a thin plate's two faces 0.6 mm apart are one edge at 1.5 m, and a
// 2 mm edge is dropped there; concentric rims 2.5 mm apart keep the outer one at 1 m.
TEST(MeshEdges, DetailFollowsTheBandsDistance) {
  TriangleMesh plate;
  AddBox(plate, SE3(), Vec3(0.05, 0.05, 0.0003), "solar", "plate");
  AddBox(plate, SE3(core::Mat3::Identity(), Vec3(0.2, 0, 0)), Vec3(0.001, 0.001, 0.001), "white", "bolt");
  const LineModel all = CreaseEdges(plate);
  EXPECT_EQ(all.lines.size(), 24u);
  DetailParams far{.focal_px = 880, .distance_m = 1.5, .min_length_px = 4, .min_separation_px = 6, .parallel_deg = 10};
  const LineModel pruned = PruneForDistance(all, far);
  EXPECT_EQ(pruned.lines.size(), 4u);   // the plate's outline once; the 2 mm bolt's edges project 1.2 px
  for (const auto& l : pruned.lines) {  // the face towards the approach side (+z), whose rim a chaser sees
    EXPECT_NEAR(pruned.points[l.p1].z(), 0.0003, 1e-7);
    EXPECT_NEAR(pruned.points[l.p2].z(), 0.0003, 1e-7);
  }
  DetailParams near = far;
  near.distance_m = 0.01;  // 6 px = 0.07 mm: both faces and the bolt resolved
  EXPECT_EQ(PruneForDistance(all, near).lines.size(), 24u);

  TriangleMesh ring;
  AddRing(ring, SE3(), 0.010, 0.0125, 0.005, 48, "metal", "ring");
  const LineModel rims = PruneForDistance(CreaseEdges(ring), far);
  ASSERT_EQ(rims.circles.size(), 1u);
  EXPECT_NEAR(rims.circles.front().radius_m, 0.0125, 1e-6);
  EXPECT_NEAR(rims.points[rims.circles.front().center].z(), 0.005, 1e-9);  // the rim nearer +z
}

// A wing of five panels with 1.5 mm gaps (0.9 px at 1.5 m): each long side is one line across
// the gaps at 1.5 m, as a hand-made far model draws it; at 0.1 m (13 px gaps) the panels stay apart.
TEST(MeshEdges, AWingsPanelsAreOneLineAcrossGapsTheBandCannotResolve) {
  TriangleMesh wing;
  for (int k = 0; k < 5; ++k)
    AddBox(wing, SE3(core::Mat3::Identity(), Vec3(0, 0.0465 * k, 0)), Vec3(0.026, 0.0225, 0.0003), "solar", "panel");
  DetailParams far{.focal_px = 880, .distance_m = 1.5, .min_length_px = 4, .min_separation_px = 6, .parallel_deg = 10};
  const LineModel m = PruneForDistance(CreaseEdges(wing), far);
  int long_sides = 0;
  for (const auto& l : m.lines) {
    const Vec3 a = m.points[l.p1], b = m.points[l.p2];
    if (std::abs(a.x() - b.x()) > 1e-9) continue;  // the across-wing edges
    ++long_sides;
    EXPECT_NEAR(std::abs(a.x()), 0.026, 1e-7);
    EXPECT_NEAR(std::abs(b.y() - a.y()), 4 * 0.0465 + 0.045, 1e-7);  // from the first panel's end to the last's
    EXPECT_NEAR(a.z(), 0.0003, 1e-7);
  }
  EXPECT_EQ(long_sides, 2);
  DetailParams near = far;
  near.distance_m = 0.1;
  int pieces = 0;
  const LineModel apart = PruneForDistance(CreaseEdges(wing), near);
  for (const auto& l : apart.lines) {
    const Vec3 a = apart.points[l.p1], b = apart.points[l.p2];
    pieces += std::abs(a.x() - b.x()) < 1e-9 && std::abs((b - a).norm() - 0.045) < 1e-7;
  }
  EXPECT_EQ(pieces, 10);  // each panel's two long sides
}

// The mock-up: its wings' outlines, bus box, docking ring and dish lips are all found.
TEST(MeshEdges, TheMockupsSalientEdgesAreFound) {
  const LineModel m = CreaseEdges(BuildSatelliteMesh({}));
  int dish_lips = 0;
  for (const auto& c : m.circles) dish_lips += std::abs(c.radius_m - 0.022) < 1e-4 ? 1 : 0;
  EXPECT_EQ(dish_lips, 4);
  int ring_rims = 0;
  for (const auto& c : m.circles) ring_rims += std::abs(c.radius_m - 0.0125) < 1e-4 ? 1 : 0;
  EXPECT_EQ(ring_rims, 2);
  EXPECT_GT(m.lines.size(), 100u);
}

}  // namespace
}  // namespace homing::models

namespace homing::models {
namespace {

// A CAD export's size: 83 334 small boxes (1 000 008 triangles), each turned its own way,
// 5 cm apart: every box keeps its twelve edges (none is collinear with or beside another's),
// and the search stays near-linear (its time is in docs/results/rendezvous.md; all pairs
// of the 10^6 edges would take hours).
TEST(MeshEdges, AMillionTriangleMeshKeepsEveryBoxsEdges) {
  constexpr int boxes = 83334;
  const TriangleMesh mesh = ScatteredBoxes(boxes, 0.05, Vec3(0.01, 0.008, 0.006));
  ASSERT_GE(mesh.triangles.size(), 1000000u);
  const LineModel creases = CreaseEdges(mesh);
  EXPECT_EQ(creases.lines.size(), 12u * boxes);
  DetailParams far;  // 1 m at 880 px: edges of 12-20 mm project to 10-18 px, 3 cm apart at least
  far.distance_m = 1.0;
  const LineModel pruned = PruneForDistance(creases, far);
  EXPECT_EQ(pruned.lines.size(), 12u * boxes);
}

}  // namespace
}  // namespace homing::models
