#pragma once
// Mesh and line-model building blocks of the parametric satellites (the mock-up, the relay
// satellite): boxes, dishes, rings, rectangle faces and circles, at a pose in the object frame.
#include <array>
#include <string>

#include "homing/core/se3.hpp"
#include "homing/models/line_model.hpp"
#include "homing/models/mesh.hpp"

namespace homing::models {

// Box centred at the pose origin; faces get materials by the direction of their normal
// (index 0..5 = +x, -x, +y, -y, +z, -z).
void AddBox(TriangleMesh& m, const core::SE3& pose, const core::Vec3& half, const std::array<std::string, 6>& materials,
            const std::string& part);
void AddBox(TriangleMesh& m, const core::SE3& pose, const core::Vec3& half, const std::string& material,
            const std::string& part);
// Shallow paraboloid dish, axis +z of the pose, rim at z = depth, vertex at 0.
void AddDish(TriangleMesh& m, const core::SE3& pose, double radius, double depth, int segments,
             const std::string& material, const std::string& part);
// Ring (thick tube) along +z of the pose from z = 0 to z = height.
void AddRing(TriangleMesh& m, const core::SE3& pose, double r_in, double r_out, double height, int segments,
             const std::string& material, const std::string& part);
// A closed cylinder (side and both caps) of the given radius from a to b.
void AddCylinderBetween(TriangleMesh& m, const core::Vec3& a, const core::Vec3& b, double radius, int segments,
                        const std::string& material, const std::string& part);
// A CAD export's size and density: `count` boxes of half-size `half` on a cubic lattice
// spacing_m apart (about count^(1/3) a side), each turned its own way so that no edge is
// collinear with or beside another box's: twelve triangles and twelve crease edges a box.
TriangleMesh ScatteredBoxes(int count, double spacing_m, const core::Vec3& half);

// A rectangle face (4 points, counter-clockwise seen from +z of the pose).
void AddRectFace(LineModel& m, const core::SE3& pose, double x0, double x1, double y0, double y1, double z,
                 const std::string& name);
// The six outward faces of a box centred at the pose origin, named prefix_+x ... prefix_-z.
void AddBoxFaces(LineModel& m, const core::SE3& pose, const core::Vec3& half, const std::string& prefix);
// A circle of the given radius in the pose's xy plane, centred at its origin.
void AddCircle(LineModel& m, const core::SE3& pose, double radius, const std::string& name);

}  // namespace homing::models
