#include "homing/sim/visible_edges.hpp"

#include <cmath>

namespace homing::sim {

std::vector<EdgeSample> SampleModelEdges(const models::RayScene& scene, int object, const models::LineModel& model,
                                         const CameraModel& camera, const core::SE3& wMc, int width_px, int height_px,
                                         double step_px) {
  std::vector<EdgeSample> out;
  const core::SE3 cMw = wMc.Inverse();
  const core::SE3& wMo = scene.pose(object);
  const auto segments = model.Segments();
  auto project = [&](const core::Vec3& p_w) {
    return std::visit([&](const auto& c) { return c.Project(cMw * p_w); }, camera);
  };
  const models::Vec3f centre = wMc.translation().cast<float>();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const core::Vec3 a = wMo * segments[k].first, b = wMo * segments[k].second;
    const auto pa = project(a), pb = project(b);
    // Sample count from the projected length (or a fine default if an end is behind).
    const double len = pa && pb ? (pa->pixel - pb->pixel).norm() : 200.0;
    const int n = std::max(2, static_cast<int>(std::ceil(len / step_px)) + 1);
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) / n;
      const core::Vec3 p = a + s * (b - a);
      EdgeSample e{static_cast<int>(k), core::Vec2::Zero(), p, false};
      if (const auto proj = project(p)) {
        e.pixel = proj->pixel;
        const bool in_image = e.pixel.x() >= 0 && e.pixel.y() >= 0 && e.pixel.x() <= width_px - 1 &&
                              e.pixel.y() <= height_px - 1;
        e.visible = in_image && scene.Visible(centre, p.cast<float>());
      }
      out.push_back(e);
    }
  }
  return out;
}

}  // namespace homing::sim
