#pragma once
// Line models from a mesh alone: the edges a camera sees on a machined target are
// its creases (two faces meeting at a dihedral angle above a threshold) and its open
// boundaries (a thin plate's rim, a dish's lip). CreaseEdges finds them once on the mesh
// (vertices welded by position first, since primitives duplicate them per face); visibility
// is the tracker's, by ray casts against the same mesh. PruneForDistance keeps the detail a
// distance band can resolve: collinear pieces it cannot tell apart (a wing's panels across
// their gaps) are joined, an edge projecting shorter than a few pixels is dropped, of two
// near-parallel edges within a pixel (a plate's two faces) the longer stays, and two about as
// long, farther apart but closer than the moving-edge search range (a panel gap's sides),
// both go: either would match the other's image edge. A curved surface's facets (faces
// meeting at less than the crease angle) become contour edges: the tracker samples those on
// the silhouette at the predicted pose (models::OnSilhouette), so a smooth body's outline is
// tracked too.
#include "homing/models/line_model.hpp"
#include "homing/models/mesh.hpp"

namespace homing::models {

struct CreaseParams {
  double crease_deg = 30.0;      // faces meeting at more than this are a crease
  bool contour_edges = true;     // keep the smooth edges for the silhouette at the pose
  double contour_min_deg = 0.5;  // flatter than this: a face's own triangulation, never a contour
  double weld_tolerance_m = 1e-6;
};

// Every crease and boundary edge as a standalone line (no faces: visibility by ray casts),
// and every smooth edge as a contour edge.
LineModel CreaseEdges(const TriangleMesh& mesh, const CreaseParams& params = {});

struct DetailParams {
  double focal_px = 880.0;         // the camera's focal length near the image centre
  double distance_m = 1.0;         // the band's distance the detail is chosen for
  double min_length_px = 4.0;      // shorter projections are dropped
  double min_separation_px = 6.0;  // near-parallel edges closer than this: the shorter is dropped
  double parallel_deg = 10.0;
  // Pieces within this of one carrier (collinear), with gaps shorter than min_length_px, are one line.
  double join_lateral_px = 0.1;
  // Parallel edges closer than this seen along the approach axis +z are one image edge (a
  // plate's two faces: the longer stays); farther but within min_separation_px and about as
  // long (a panel gap's sides), both are dropped.
  double same_edge_px = 1.0;
};
LineModel PruneForDistance(const LineModel& lines, const DetailParams& params);

}  // namespace homing::models
