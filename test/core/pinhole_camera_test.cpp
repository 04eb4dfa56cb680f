// Pinhole with OpenCV distortion: projection against cv::projectPoints (the oracle) to
// 1e-6 px, analytic Jacobians against finite differences, back-projection round trips.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "homing/core/pinhole_camera.hpp"
#include "test_util.hpp"

namespace homing::core {
namespace {

PinholeCamera DistortedCamera() {
  PinholeCamera c;
  c.width_px = 1280;
  c.height_px = 960;
  c.fx = 1100.5;
  c.fy = 1098.25;
  c.cx = 641.3;
  c.cy = 478.9;
  c.distortion = Distortion{-0.28, 0.09, 0.0012, -0.0008, -0.012, 0.05, -0.01, 0.003};
  return c;
}

std::vector<Vec3> Points(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-0.5, 0.5), z(0.5, 10.0);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) {
    const double d = z(rng);
    out.emplace_back(xy(rng) * d, xy(rng) * d * 0.75, d);
  }
  return out;
}

TEST(PinholeCamera, ProjectionEqualsOpenCvProjectPoints) {
  for (int variant = 0; variant < 3; ++variant) {
    PinholeCamera cam = DistortedCamera();
    if (variant == 1) cam.distortion = Distortion{-0.2, 0.05, 0.001, 0.002, 0.0, 0, 0, 0};  // 5 coefficients
    if (variant == 2) cam.distortion = Distortion{};
    const auto pts = Points(11 + variant, 500);
    std::vector<cv::Point3d> object;
    for (const auto& p : pts) object.emplace_back(p.x(), p.y(), p.z());
    const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    const auto d = cam.distortion.ToArray();
    const cv::Mat D(1, 8, CV_64F, const_cast<double*>(d.data()));
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, image);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto p = cam.Project(pts[i]);
      ASSERT_TRUE(p);
      EXPECT_NEAR(p->pixel.x(), image[i].x, 1e-6);
      EXPECT_NEAR(p->pixel.y(), image[i].y, 1e-6);
    }
  }
}

TEST(PinholeCamera, JacobianMatchesFiniteDifferences) {
  const PinholeCamera cam = DistortedCamera();
  for (const Vec3& p : Points(3, 200)) {
    const auto proj = cam.Project(p);
    ASSERT_TRUE(proj);
    const Mat23 num = test::NumericJacobian23([&](const Vec3& q) { return *cam.ProjectPoint(q); }, p);
    EXPECT_NEAR((proj->J_pixel_point - num).norm() / num.norm(), 0.0, 1e-7);
  }
}

TEST(PinholeCamera, UnprojectInvertsProject) {
  const PinholeCamera cam = DistortedCamera();
  for (const Vec3& p : Points(4, 300)) {
    const auto px = cam.ProjectPoint(p);
    ASSERT_TRUE(px);
    const auto ray = cam.Unproject(*px);
    ASSERT_TRUE(ray);
    EXPECT_NEAR((ray->direction - p.normalized()).norm(), 0.0, 1e-11);
  }
}

TEST(PinholeCamera, BehindCameraAndNaNAreReportedNotProjected) {
  const PinholeCamera cam = DistortedCamera();
  EXPECT_EQ(cam.Project(Vec3(0, 0, -1)).error(), ProjectionError::kBehindCamera);
  EXPECT_EQ(cam.Project(Vec3(0, 0, 0)).error(), ProjectionError::kBehindCamera);
  EXPECT_EQ(cam.Project(Vec3(std::nan(""), 0, 1)).error(), ProjectionError::kNotFinite);
  EXPECT_EQ(cam.Unproject(Vec2(std::nan(""), 1)).error(), ProjectionError::kNotFinite);
}

TEST(PinholeCamera, ValidateNamesTheBadField) {
  PinholeCamera cam;
  cam.fy = -3;
  EXPECT_NE(cam.Validate().error().ToString().find("fy"), std::string::npos);
  cam = PinholeCamera{};
  cam.distortion.k2 = std::nan("");
  EXPECT_NE(cam.Validate().error().ToString().find("k2"), std::string::npos);
  EXPECT_TRUE(PinholeCamera{}.Validate());
}

TEST(PinholeCamera, InImageUsesPixelCentreConvention) {
  PinholeCamera cam;  // 640 x 480
  EXPECT_TRUE(cam.InImage(Vec2(-0.5, -0.5)));
  EXPECT_TRUE(cam.InImage(Vec2(639.5, 479.5)));
  EXPECT_FALSE(cam.InImage(Vec2(639.6, 10)));
  EXPECT_FALSE(cam.InImage(Vec2(10, 10), 10.6));
}

}  // namespace
}  // namespace homing::core
