// homing's ViSP camera XML reader/writer against ViSP's vpXmlParserCamera, and the
// pinhole-with-kud model against vpMeterPixelConversion.
#include <gtest/gtest.h>

#include <filesystem>

#include "homing/core/camera_io.hpp"
#include "homing/visp/oracle.hpp"

#include "test_dir.hpp"

namespace {

using homing::core::PinholeCamera;

std::filesystem::path TempPath(const std::string& name) {
  static const homing::testutil::TestDir dir("oracle");  // removed when the test process exits
  return dir / name;
}

PinholeCamera Camera() {
  PinholeCamera c;
  c.width_px = 640;
  c.height_px = 480;
  c.fx = 600.25;
  c.fy = 598.5;
  c.cx = 321.75;
  c.cy = 243.125;
  c.distortion.k1 = -0.0812;
  return c;
}

TEST(CameraOracle, OurXmlLoadsInViSPWithTheSameParameters) {
  const auto path = TempPath("ours.xml");
  ASSERT_TRUE(homing::core::WriteVispCameraXml(path, Camera(), "chaser"));
  const auto v = homing::visp::VispLoadCameraXml(path.string(), "chaser", true);
  ASSERT_TRUE(v.ok) << v.error;
  EXPECT_EQ(v.width, 640);
  EXPECT_EQ(v.height, 480);
  EXPECT_DOUBLE_EQ(v.px, 600.25);
  EXPECT_DOUBLE_EQ(v.py, 598.5);
  EXPECT_DOUBLE_EQ(v.u0, 321.75);
  EXPECT_DOUBLE_EQ(v.v0, 243.125);
  EXPECT_DOUBLE_EQ(v.kud, -0.0812);
  EXPECT_NEAR(v.kdu, homing::core::FitVispKdu(Camera()), 1e-15);
  std::filesystem::remove(path);
}

TEST(CameraOracle, ViSPXmlReadsBackAndProjectsLikeViSP) {
  homing::visp::VispCamera v;
  v.width = 800;
  v.height = 600;
  v.px = 750.5;
  v.py = 752.25;
  v.u0 = 401.5;
  v.v0 = 298.75;
  v.kud = 0.123;
  v.kdu = -0.118;
  v.has_distortion = true;
  const auto path = TempPath("visp.xml");
  ASSERT_TRUE(homing::visp::VispSaveCameraXml(path.string(), "lab", v));
  const auto ours = homing::core::ReadVispCameraXml(path, "lab");
  ASSERT_TRUE(ours) << ours.error().ToString();
  EXPECT_EQ(ours->width_px, 800);
  EXPECT_DOUBLE_EQ(ours->fx, 750.5);
  EXPECT_DOUBLE_EQ(ours->distortion.k1, 0.123);
  for (double x = -0.4; x <= 0.4; x += 0.1) {
    for (double y = -0.3; y <= 0.3; y += 0.1) {
      const auto p = ours->ProjectPoint(homing::core::Vec3(x, y, 1.0));
      ASSERT_TRUE(p);
      const Eigen::Vector2d q = homing::visp::VispMeterToPixel(v, x, y);
      EXPECT_NEAR((*p - q).norm(), 0.0, 1e-9) << x << "," << y;
    }
  }
  // ViSP saved only the model with distortion: asking for the one without fails in
  // both readers, and ours says which element is missing.
  EXPECT_FALSE(homing::visp::VispLoadCameraXml(path.string(), "lab", false).ok);
  const auto undistorted = homing::core::ReadVispCameraXml(path, "lab", false);
  ASSERT_FALSE(undistorted);
  EXPECT_EQ(undistorted.error().field, "model");
  std::filesystem::remove(path);
}

}  // namespace
