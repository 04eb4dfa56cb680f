// The target's projection mask against OpenCV filling every triangle: the mask skips the
// triangles whose pixels are set already, and must not differ by a pixel for it.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "homing/core/so3.hpp"
#include "homing/models/mesh_primitives.hpp"
#include "homing/models/space_scaling.hpp"
#include "homing/tracker/edge/mesh_mask.hpp"

namespace homing::tracker::edge {
namespace {

using core::SE3;
using core::Vec3;

cv::Mat EveryTriangleFilled(const cv::Size& size, const core::Camera& camera, const models::TriangleMesh& mesh,
                            const SE3& cMo) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    cv::Point tri[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const Vec3 p_c = cMo * mesh.vertices[t[k]].cast<double>();
      if (!ok || p_c.z() < 1e-3) {
        ok = false;
        continue;
      }
      const auto p = camera.ProjectPoint(p_c);
      ok = p && std::abs(p->x()) < 1e5 && std::abs(p->y()) < 1e5;
      if (ok) tri[k] = cv::Point(static_cast<int>(p->x() * 16), static_cast<int>(p->y() * 16));
    }
    if (ok) cv::fillConvexPoly(mask, tri, 3, cv::Scalar(255), cv::LINE_8, 4);
  }
  return mask;
}

TEST(ProjectMeshMask, IsEveryTriangleFilled) {
  // Dense small boxes (overdraw: most triangles inside others), a large plate, and parts
  // off the image's edges.
  models::TriangleMesh mesh = models::ScatteredBoxes(3000, 0.012, Vec3(0.004, 0.003, 0.002));
  models::AddBox(mesh, SE3(core::ExpSO3(Vec3(0.2, 0.1, 0.3)), Vec3(0.1, 0.1, 0.0)), Vec3(0.2, 0.15, 0.002), "white",
                 "plate");
  const core::Camera camera(models::SpaceScaling{}.LabCamera());
  const cv::Size size(camera.width_px(), camera.height_px());
  int differing = 0, filled = 0;
  for (const double distance_m : {0.25, 0.6, 1.5}) {
    for (const double x_m : {-0.2, 0.0, 0.15}) {
      const SE3 cMo(core::ExpSO3(Vec3(0.3, -0.4, 0.2)), Vec3(x_m, 0.05, distance_m));
      const cv::Mat mask = ProjectMeshMask(size, camera, mesh, cMo);
      differing += cv::countNonZero(mask != EveryTriangleFilled(size, camera, mesh, cMo));
      filled += cv::countNonZero(mask);
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(filled, 100000);  // the views do cover the image
}

}  // namespace
}  // namespace homing::tracker::edge
