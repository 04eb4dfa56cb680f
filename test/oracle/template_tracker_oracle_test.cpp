// ViSP's ZNCC template tracker through the adapter, the rover kinds' affine peer: on a
// smooth random texture shifted by a known subpixel amount (and then also magnified by
// 5 %, seed 001's step), the template centre it reports moves by that amount. Checks
// the adapter's corner order and centre (ViSP's (i, j) against homing's (u, v)) and its
// removal of ViSP's own 0.3 px convergence bias.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "homing/visp/template_tracker.hpp"

namespace homing {
namespace {

cv::Mat Texture() {
  cv::Mat noise(480, 640, CV_32F);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 3.0);
  cv::normalize(smooth, smooth, 0.0, 255.0, cv::NORM_MINMAX);
  return smooth;
}

// The texture seen through x' = c + s (x - c) + t.
cv::Mat Warped(const cv::Mat& texture, double scale, const cv::Point2d& shift, const cv::Point2d& centre) {
  cv::Mat M = (cv::Mat_<double>(2, 3) << scale, 0, centre.x * (1 - scale) + shift.x, 0, scale,
               centre.y * (1 - scale) + shift.y);
  cv::Mat out, grey8;
  cv::warpAffine(texture, out, M, texture.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  out.convertTo(grey8, CV_8U);
  return grey8;
}

visp::GreyView View(const cv::Mat& m) { return {m.ptr<std::uint8_t>(0), m.cols, m.rows, static_cast<int>(m.step[0])}; }

TEST(VispTemplateTracker, ReportsTheShiftedAndMagnifiedCentre) {
  const cv::Mat texture = Texture();
  const cv::Point2d c(300.0, 220.0);
  const cv::Mat first = Warped(texture, 1.0, {0, 0}, c);
  visp::TemplateTrackerSettings s;
  s.box_px = 41;
  s.pyramid_levels = 2, s.iteration_max = 100;
  std::string error;
  auto tracker = visp::ZnccTemplateTracker::Create(View(first), Eigen::Vector2d(c.x, c.y), s, error);
  ASSERT_TRUE(tracker) << error;
  const cv::Point2d shift(2.3, -1.6);
  const cv::Mat second = Warped(texture, 1.0, shift, c);
  const auto moved = tracker->Track(View(second));
  ASSERT_TRUE(moved) << tracker->error();
  EXPECT_NEAR(moved->x(), c.x + shift.x, 0.1);
  EXPECT_NEAR(moved->y(), c.y + shift.y, 0.1);
  const cv::Mat third = Warped(texture, 1.05, shift + cv::Point2d(1.5, 1.0), c);
  const auto zoomed = tracker->Track(View(third));
  ASSERT_TRUE(zoomed) << tracker->error();
  EXPECT_NEAR(zoomed->x(), c.x + shift.x + 1.5, 0.2);
  EXPECT_NEAR(zoomed->y(), c.y + shift.y + 1.0, 0.2);
}

TEST(VispTemplateTracker, RefusesATemplateOffTheImage) {
  const cv::Mat first = Warped(Texture(), 1.0, {0, 0}, {0, 0});
  std::string error;
  EXPECT_FALSE(visp::ZnccTemplateTracker::Create(View(first), Eigen::Vector2d(5, 5), {}, error));
  EXPECT_EQ(error, "the template leaves the first image");
}

}  // namespace
}  // namespace homing
