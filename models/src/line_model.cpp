#include "homing/models/line_model.hpp"

#include <set>

namespace homing::models {

void LineModel::Append(const LineModel& other, const core::SE3& oMother) {
  const int base = static_cast<int>(points.size());
  for (const auto& p : other.points) points.push_back(oMother * p);
  for (ModelLine l : other.lines) {
    l.p1 += base, l.p2 += base;
    lines.push_back(l);
  }
  for (ModelFace f : other.faces) {
    for (int& p : f.points) p += base;
    faces.push_back(f);
  }
  for (ModelCylinder c : other.cylinders) {
    c.p1 += base, c.p2 += base;
    cylinders.push_back(c);
  }
  for (ModelCircle c : other.circles) {
    c.center += base, c.p1 += base, c.p2 += base;
    circles.push_back(c);
  }
  for (ModelContourEdge e : other.contour_edges) {
    e.p1 += base, e.p2 += base, e.q1 += base, e.q2 += base;
    contour_edges.push_back(e);
  }
}

bool OnSilhouette(const core::Vec3& a, const core::Vec3& b, const core::Vec3& q1, const core::Vec3& q2,
                  const core::Vec3& eye) {
  const core::Vec3 n = (b - a).cross(eye - a);  // normal of the plane through the edge and the eye
  return n.dot(q1 - a) * n.dot(q2 - a) > 0.0;   // both faces on one side: the surface folds away
}

std::vector<std::pair<core::Vec3, core::Vec3>> LineModel::Segments() const {
  std::vector<std::pair<core::Vec3, core::Vec3>> out;
  std::set<std::pair<int, int>> seen;
  auto add = [&](int a, int b) {
    if (seen.insert({std::min(a, b), std::max(a, b)}).second) out.emplace_back(points[a], points[b]);
  };
  for (const auto& l : lines) add(l.p1, l.p2);
  for (const auto& f : faces) {
    for (std::size_t i = 0; i < f.points.size(); ++i) add(f.points[i], f.points[(i + 1) % f.points.size()]);
  }
  return out;
}

}  // namespace homing::models
