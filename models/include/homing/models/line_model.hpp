#pragma once
// A line model for the model-based tracker, as ViSP's .cao files describe one: points,
// line segments, polygonal faces (for visibility), cylinders and circles, each with an
// optional name and level-of-detail settings. Coordinates in metres, object frame.
#include <optional>
#include <string>
#include <vector>

#include "homing/core/se3.hpp"
#include "homing/core/types.hpp"

namespace homing::models {

struct LodSettings {
  std::optional<bool> use_lod;
  std::optional<double> min_line_length_threshold;   // pixels
  std::optional<double> min_polygon_area_threshold;  // square pixels
};

struct ModelLine {
  int p1 = 0, p2 = 0;
  std::string name;
  LodSettings lod;
};

struct ModelFace {
  std::vector<int> points;  // polygon, counter-clockwise seen from outside
  std::string name;
  LodSettings lod;
};

struct ModelCylinder {
  int p1 = 0, p2 = 0;  // axis end points
  double radius_m = 0.0;
  std::string name;
  LodSettings lod;
};

struct ModelCircle {
  int center = 0, p1 = 0, p2 = 0;  // p1, p2: two further points on the circle's plane
  double radius_m = 0.0;
  std::string name;
  LodSettings lod;
};

// A smooth edge of a mesh (its two faces meet at less than the crease angle): on the
// silhouette when seen from where both faces lie on one side of the plane through the edge
// and the eye, i.e. one face turns away (the contour generator of a curved surface).
// Mesh-derived (models/mesh_edges.hpp); .cao files have no such element.
struct ModelContourEdge {
  int p1 = 0, p2 = 0;  // the edge
  int q1 = 0, q2 = 0;  // the third vertex of each of its two faces
  std::string name;
};

// The edge a-b with its faces' third vertices q1, q2 is on the silhouette seen from eye.
bool OnSilhouette(const core::Vec3& a, const core::Vec3& b, const core::Vec3& q1, const core::Vec3& q2,
                  const core::Vec3& eye);

struct LineModel {
  std::vector<core::Vec3> points;
  std::vector<ModelLine> lines;  // segments that are not face edges
  std::vector<ModelFace> faces;
  std::vector<ModelCylinder> cylinders;
  std::vector<ModelCircle> circles;
  std::vector<ModelContourEdge> contour_edges;  // sampled where OnSilhouette at the pose

  // Appends another model with its points transformed (the `load(...)` of .cao files).
  void Append(const LineModel& other, const core::SE3& oMother);
  // Every straight segment the tracker samples: standalone lines and face edges
  // (each undirected edge once).
  std::vector<std::pair<core::Vec3, core::Vec3>> Segments() const;
};

}  // namespace homing::models
