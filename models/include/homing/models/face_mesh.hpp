#pragma once
// A line model's faces as a triangle mesh, for the tracker's exact visibility when the
// user gives only a .cao file (no surface mesh): each (convex) polygon fanned into
// triangles. Embree intersects both sides of a triangle, so the file's face orientation
// does not matter for occlusion.
#include <string>

#include "homing/models/line_model.hpp"
#include "homing/models/mesh.hpp"

namespace homing::models {

TriangleMesh MeshFromFaces(const LineModel& model, const std::string& material = "white_paint");

}  // namespace homing::models
