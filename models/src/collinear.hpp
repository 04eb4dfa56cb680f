#pragma once
// The collinearity of mesh-derived edges, shared by the crease chains (mesh_edges.cpp) and
// the band's joins (mesh_detail.cpp).
namespace homing::models {

constexpr double kCollinearCos = 0.9986;  // 3 deg

}  // namespace homing::models
