// Illumination events from the image alone: an abrupt fall of the target's flux is low
// light, an abrupt rise its return; the slow growth of an approach is no event.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "homing/tracker/edge/illumination_monitor.hpp"

namespace homing::tracker::edge {
namespace {

// A black image with a lit disc of `radius_px` at grey level `dn`.
cv::Mat Target(double radius_px, double dn) {
  cv::Mat image(480, 640, CV_8U, cv::Scalar(0));
  cv::circle(image, {320, 240}, static_cast<int>(radius_px), cv::Scalar(dn), cv::FILLED);
  return image;
}

TEST(IlluminationMonitor, AbruptFallIsLowLightAbruptRiseItsReturnSlowGrowthNothing) {
  IlluminationMonitor monitor;
  int events = 0;
  // An approach: the disc grows from 40 to 80 px radius over 200 frames (4x the flux).
  for (int k = 0; k < 200; ++k) {
    if (monitor.Update(Target(40.0 + 0.2 * k, 180.0))) ++events;
  }
  EXPECT_EQ(events, 0);
  EXPECT_EQ(monitor.level(), LightLevel::kGood);
  // The sun drops to a quarter: low light on that very frame, and it stays low.
  auto event = monitor.Update(Target(80.0, 45.0));
  ASSERT_TRUE(event);
  EXPECT_EQ(*event, LightLevel::kLow);
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(monitor.Update(Target(80.0 + 0.2 * k, 45.0))) << k;
  // A change of sun direction in good light that dims the target by 20 % is no event ...
  event = monitor.Update(Target(84.0, 180.0));
  ASSERT_TRUE(event);
  EXPECT_EQ(*event, LightLevel::kGood);
  EXPECT_FALSE(monitor.Update(Target(84.0, 144.0)));
  // ... and an empty frame (no target) neither crashes nor decides.
  EXPECT_FALSE(IlluminationMonitor().Update(cv::Mat()));
}

}  // namespace
}  // namespace homing::tracker::edge
