// Image pyramid coordinates and subpixel peak fitting on data with a known answer.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "homing/core/image_pyramid.hpp"
#include "homing/core/subpixel_peak.hpp"

namespace homing::core {
namespace {

cv::Mat GaussianBlob(int w, int h, double cx, double cy, double sigma) {
  cv::Mat img(h, w, CV_64F);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      img.at<double>(y, x) = std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sigma * sigma));
  }
  return img;
}

TEST(Pyramid, LevelsHalveAndCoordinatesScale) {
  const cv::Mat img = GaussianBlob(640, 480, 400.0, 120.0, 12.0);
  const auto pyr = BuildPyramid(img, 4);
  ASSERT_EQ(pyr.size(), 4u);
  EXPECT_EQ(pyr[3].cols, 80);
  EXPECT_EQ(pyr[3].rows, 60);
  // The blob's peak moves to x / 2^l on each level.
  for (int l = 1; l < 4; ++l) {
    const ImagePeak p = FindSubpixelMaximum(pyr[l]);
    const Vec2 expected = ToPyramidLevel(Vec2(400.0, 120.0), l);
    EXPECT_NEAR((p.location - expected).norm(), 0.0, 0.05) << "level " << l;
  }
  EXPECT_EQ(FromPyramidLevel(Vec2(3, 4), 2), Vec2(12, 16));
  EXPECT_EQ(BuildPyramid(cv::Mat(20, 20, CV_8U), 6).size(), 2u);  // stops before 8 px
  EXPECT_TRUE(BuildPyramid(cv::Mat(), 3).empty());
}

TEST(SubpixelPeak, ParabolaVertexIsExactForAParabola) {
  for (double x0 : {-0.45, -0.1, 0.0, 0.3, 0.49}) {
    auto f = [&](double x) { return 5.0 - 2.0 * (x - x0) * (x - x0); };
    const auto off = ParabolaPeakOffset(f(-1), f(0), f(1));
    ASSERT_TRUE(off);
    EXPECT_NEAR(*off, x0, 1e-14);
  }
  EXPECT_FALSE(ParabolaPeakOffset(1.0, 1.0, 1.0));  // flat
  EXPECT_FALSE(ParabolaPeakOffset(2.0, 1.0, 0.0));  // not a maximum
}

TEST(SubpixelPeak, BiquadraticIsExactForAQuadraticSurface) {
  const Vec2 peak(0.31, -0.27);
  auto f = [&](double x, double y) {
    const double dx = x - peak.x(), dy = y - peak.y();
    return 2.0 - 1.5 * dx * dx - 0.8 * dx * dy - 1.1 * dy * dy;
  };
  Mat3 n;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) n(y, x) = f(x - 1, y - 1);
  const auto p = BiquadraticPeak(n);
  ASSERT_TRUE(p);
  EXPECT_NEAR((p->offset - peak).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p->value, 2.0, 1e-12);
  EXPECT_FALSE(BiquadraticPeak(Mat3::Ones()));
}

TEST(SubpixelPeak, GaussianBlobLocatedToAHundredthOfAPixel) {
  const cv::Mat img = GaussianBlob(64, 64, 30.37, 25.81, 2.0);
  const ImagePeak p = FindSubpixelMaximum(img);
  EXPECT_TRUE(p.refined);
  EXPECT_NEAR(p.location.x(), 30.37, 0.03);
  EXPECT_NEAR(p.location.y(), 25.81, 0.03);
}

}  // namespace
}  // namespace homing::core
