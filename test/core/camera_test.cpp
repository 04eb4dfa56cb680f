// core::Camera, the one camera type: for every model it projects, unprojects and scales
// exactly as the model itself does, and point stereo through it equals stereo through the
// models (so the rover's CAHVOR navcams and the chaser's pinhole share one code path).
#include <gtest/gtest.h>

#include <random>

#include "homing/core/camera.hpp"
#include "homing/core/camera_conversion.hpp"
#include "homing/core/placed_camera.hpp"
#include "homing/core/so3.hpp"
#include "homing/core/stereo.hpp"

namespace homing::core {
namespace {

PinholeCamera Pinhole() {
  PinholeCamera c;
  c.width_px = 1024;
  c.height_px = 768;
  c.fx = c.fy = 1290.0;
  c.cx = 511.5, c.cy = 383.5;
  c.distortion.k1 = -0.12;
  c.distortion.k2 = 0.03;
  return c;
}

CahvorCamera Cahvor(double baseline_offset_m) {
  auto m = PinholeToCahvor(Pinhole(), SE3(Mat3::Identity(), Vec3(baseline_offset_m, 0, 0)));
  m->O = Vec3(0.01, -0.004, 1.0).normalized();
  return *m;
}

TEST(Camera, EveryModelProjectsAndUnprojectsAsItself) {
  CahvoreCamera cahvore{Cahvor(0.0), Vec3(0.001, 0.002, 0.0), 1.0};
  const std::vector<Camera> cameras = {Camera(Pinhole()), Camera(Cahvor(0.0).cahv), Camera(Cahvor(0.0)),
                                       Camera(cahvore)};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3), z(0.5, 5.0);
  for (const Camera& camera : cameras) {
    EXPECT_TRUE(camera.Validate()) << camera.Name();
    EXPECT_EQ(camera.width_px(), 1024) << camera.Name();
    for (int i = 0; i < 50; ++i) {
      const Vec3 p(u(rng), u(rng), z(rng));
      const auto a = camera.Project(p);
      const auto b = std::visit([&](const auto& m) { return m.Project(p); }, camera.model());
      ASSERT_TRUE(a && b) << camera.Name();
      EXPECT_EQ(a->pixel, b->pixel) << camera.Name();
      EXPECT_EQ(a->J_pixel_point, b->J_pixel_point) << camera.Name();
      EXPECT_LT((*camera.ProjectPoint(p) - a->pixel).norm(), 1e-9) << camera.Name();  // the pinhole's cheaper path
      const auto ray = camera.Unproject(a->pixel);
      ASSERT_TRUE(ray) << camera.Name();
      EXPECT_LT((ray->origin + ray->direction * (p - ray->origin).norm() - p).norm(), 1e-6) << camera.Name();
    }
  }
}

TEST(Camera, ScaledImageIsAPyramidLevel) {
  for (const Camera& camera : {Camera(Pinhole()), Camera(Cahvor(0.0))}) {
    const Camera half = camera.ScaledImage(0.5);
    EXPECT_EQ(half.width_px(), 512);
    EXPECT_EQ(half.height_px(), 384);
    for (const Vec3& p : {Vec3(0.1, -0.05, 1.0), Vec3(-0.3, 0.2, 2.0)}) {
      EXPECT_LT((*half.ProjectPoint(p) - 0.5 * *camera.ProjectPoint(p)).norm(), 1e-9) << camera.Name();
    }
  }
}

TEST(Camera, StereoThroughTheCameraTypeEqualsStereoThroughTheModels) {
  const CahvorCamera left = Cahvor(0.0), right = Cahvor(0.2);
  const Vec3 p(0.4, -0.2, 6.0);
  const Vec2 pl = left.Project(p)->pixel, pr = right.Project(p)->pixel;
  const auto direct = TriangulatePixels(left, pl, right, pr, 0.2);
  const auto through = TriangulatePixels(Camera(left), pl, Camera(right), pr, 0.2);
  ASSERT_TRUE(direct && through);
  EXPECT_EQ(direct->point, through->point);
  EXPECT_LT((through->point - p).norm(), 1e-6);
  EXPECT_EQ(direct->covariance, through->covariance);
}

// The centre, axes and focal length a stereo rig needs (eq. 1's baseline and f, the template
// warp's axes) are the same whether a camera is a placed pinhole or its exact CAHVOR model.
TEST(Camera, CentreAxesAndFocalLengthAgreeAcrossModels) {
  PinholeCamera pinhole = Pinhole();
  pinhole.distortion = Distortion{};  // PinholeToCahvor is exact without distortion
  const SE3 sMc(ExpSO3(Vec3(0.1, -0.4, 0.25)), Vec3(1.0, -2.0, 1.5));
  const PlacedCamera placed{pinhole, sMc.Inverse()};
  const auto cahvor = PinholeToCahvor(pinhole, sMc);
  ASSERT_TRUE(cahvor);
  const PlacedCamera as_cahvor{*cahvor};
  for (const PlacedCamera& c : {placed, as_cahvor}) {
    EXPECT_LT((c.Center() - sMc.translation()).norm(), 1e-12);
    EXPECT_LT((c.Axes() - sMc.rotation().transpose()).norm(), 1e-12);
    EXPECT_NEAR(c.model.FocalPx(), 1290.0, 1e-9);
    const Vec3 p_s(3.0, 0.5, -0.2);
    EXPECT_LT((c.InCamera(p_s) - sMc.Inverse() * p_s).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace homing::core
