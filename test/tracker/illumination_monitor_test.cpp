// Illumination events from the image alone: an abrupt fall of the target's flux is low
// light, an abrupt rise its return; the slow growth of an approach is no event.
#include <gtest/gtest.h>

#include <cmath>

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

// The site-match cue on illumination_single.yaml's measured found fractions about its 74 s
// low sun (0.91-0.92, then 0.70, 0.67, 0.66 while the flux rises 1.47x) and its 88 s return
// (0.56-0.62, then 0.74-0.79): low on the first frame of the fall, good on the first of the
// rise; a change of model restarts the average instead of deciding; the frame-to-frame
// wobble (up to 0.08 measured away from the changes) is nothing.
TEST(IlluminationMonitor, SiteMatchesTellALowSunThatRaisesTheFlux) {
  IlluminationMonitor monitor;
  ASSERT_FALSE(monitor.Update(Target(60.0, 120.0)));
  const int sites = 136;
  auto found = [&](double fraction) { return static_cast<int>(std::lround(fraction * sites)); };
  for (int k = 0; k < 30; ++k) {
    EXPECT_FALSE(monitor.UpdateSites(sites, found(k % 2 ? 0.92 : 0.84), 0)) << k;  // wobble of 0.08
    EXPECT_FALSE(monitor.Update(Target(60.0, 120.0)));
  }
  EXPECT_FALSE(monitor.Update(Target(60.0, 176.0)));            // the low sun: more flux, no flux event ...
  const auto low = monitor.UpdateSites(sites, found(0.70), 0);  // ... but the sites fade
  ASSERT_TRUE(low);
  EXPECT_EQ(*low, LightLevel::kLow);
  for (double f : {0.67, 0.66, 0.66, 0.61, 0.56, 0.62}) EXPECT_FALSE(monitor.UpdateSites(sites, found(f), 0)) << f;
  // A model forced in low light: its own fraction, no event from the change itself.
  EXPECT_FALSE(monitor.UpdateSites(53, 22, 1));
  EXPECT_FALSE(monitor.UpdateSites(53, 23, 1));
  const auto good = monitor.UpdateSites(53, 33, 1);  // 0.42 -> 0.62: the light is back
  ASSERT_TRUE(good);
  EXPECT_EQ(*good, LightLevel::kGood);
  EXPECT_EQ(monitor.level(), LightLevel::kGood);
  EXPECT_FALSE(monitor.UpdateSites(5, 0, 1));  // too few sites to judge
}

}  // namespace
}  // namespace homing::tracker::edge
