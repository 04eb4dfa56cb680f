#include "homing/sim/visible_edges.hpp"

#include <cmath>
#include <numbers>

namespace homing::sim {

std::vector<EdgeSample> SampleModelEdges(const models::RayScene& scene, int object, const models::LineModel& model,
                                         const core::Camera& camera, const core::SE3& wMc, double step_px) {
  std::vector<EdgeSample> out;
  const core::SE3 cMw = wMc.Inverse();
  const core::SE3& wMo = scene.pose(object);
  const models::Vec3f eye = wMc.translation().cast<float>();
  auto project = [&](const core::Vec3& p_w) { return camera.Project(cMw * p_w); };
  auto add = [&](int index, const core::Vec3& p) {
    EdgeSample e{index, core::Vec2::Zero(), p, false};
    if (const auto proj = project(p)) {
      e.pixel = proj->pixel;
      const bool in_image = e.pixel.x() >= 0 && e.pixel.y() >= 0 && e.pixel.x() <= camera.width_px() - 1 &&
                            e.pixel.y() <= camera.height_px() - 1;
      e.visible = in_image && scene.Visible(eye, p.cast<float>());
    }
    out.push_back(e);
  };
  // Samples for a curve of image length `length_px` (a fine default if part is behind).
  auto count = [&](double length_px, int minimum) {
    return std::max(minimum, static_cast<int>(std::ceil(length_px / step_px)) + 1);
  };
  const auto segments = model.Segments();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const core::Vec3 a = wMo * segments[k].first, b = wMo * segments[k].second;
    const auto pa = project(a), pb = project(b);
    const int n = count(pa && pb ? (pa->pixel - pb->pixel).norm() : 200.0, 2);
    for (int i = 0; i < n; ++i) add(static_cast<int>(k), a + (i + 0.5) / n * (b - a));
  }
  for (std::size_t k = 0; k < model.circles.size(); ++k) {
    const models::ModelCircle& c = model.circles[k];
    const core::Vec3 centre = wMo * model.points[c.center];
    const core::Vec3 u = (wMo * model.points[c.p1] - centre).normalized();
    core::Vec3 v = wMo * model.points[c.p2] - centre;
    v = (v - v.dot(u) * u).normalized();
    auto at = [&](double angle) { return centre + c.radius_m * (std::cos(angle) * u + std::sin(angle) * v); };
    double length_px = 0.0;  // image perimeter from a 32-gon
    for (int i = 0; i < 32 && length_px >= 0.0; ++i) {
      const auto p0 = project(at(2 * std::numbers::pi * i / 32)), p1 = project(at(2 * std::numbers::pi * (i + 1) / 32));
      length_px = p0 && p1 ? length_px + (p0->pixel - p1->pixel).norm() : -1.0;
    }
    const int n = count(length_px >= 0.0 ? length_px : 200.0, 8);
    for (int i = 0; i < n; ++i) add(static_cast<int>(segments.size() + k), at(2 * std::numbers::pi * i / n));
  }
  return out;
}

}  // namespace homing::sim
