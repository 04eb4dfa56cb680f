// The truncated distance transform against OpenCV's exact one (DIST_L2, DIST_MASK_PRECISE):
// the same float wherever either is within the radius, on a real image's edges and on
// sparse and dense random ones.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "homing/tracker/edge/truncated_distance.hpp"

namespace homing::tracker::edge {
namespace {

// Pixels where the two disagree: a value within the radius on either side that differs.
int Disagreements(const cv::Mat& free, int radius) {
  cv::Mat exact;
  cv::distanceTransform(free, exact, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat ours, column;
  TruncatedDistance(free, radius, ours, column);
  int bad = 0;
  for (int y = 0; y < free.rows; ++y)
    for (int x = 0; x < free.cols; ++x) {
      const float a = exact.at<float>(y, x), b = ours.at<float>(y, x);
      if ((a <= radius || b <= radius) && a != b) ++bad;
    }
  return bad;
}

TEST(TruncatedDistance, EqualsOpenCvsExactTransformWithinTheRadius) {
  const cv::Mat cube =
      cv::imread("/usr/share/visp-images-data/ViSP-images/mbt/cube/image0000.pgm", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(cube.empty());
  cv::Mat edges;
  cv::Canny(cube, edges, 20, 50, 3, true);
  const cv::Mat free = 255 - edges;
  for (const int radius : {1, 3, 10, 40}) EXPECT_EQ(Disagreements(free, radius), 0) << "radius " << radius;

  std::mt19937 rng(3);
  for (const double density : {0.0005, 0.02, 0.3}) {
    cv::Mat random(97, 131, CV_8U);  // odd sizes: the borders
    std::bernoulli_distribution edge(density);
    for (int y = 0; y < random.rows; ++y)
      for (int x = 0; x < random.cols; ++x) random.at<std::uint8_t>(y, x) = edge(rng) ? 0 : 255;
    for (const int radius : {2, 10, 127}) EXPECT_EQ(Disagreements(random, radius), 0) << density << ", " << radius;
  }
  cv::Mat none(40, 50, CV_8U, cv::Scalar(255));  // no feature at all: every value past the radius
  cv::Mat far, column;
  TruncatedDistance(none, 10, far, column);
  double least = 0;
  cv::minMaxLoc(far, &least);
  EXPECT_GT(least, 10.0);
}

}  // namespace
}  // namespace homing::tracker::edge
