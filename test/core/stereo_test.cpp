// Point stereo and the seed 001 accuracy model: Table I is reproduced to its printed
// digits, and the triangulation covariance matches a Monte-Carlo estimate and eq. 1.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "homing/core/camera_conversion.hpp"
#include "homing/core/pinhole_camera.hpp"
#include "homing/core/stereo.hpp"

namespace homing::core {
namespace {

// Seed 001 section 4.2: 1/3-in. CCD, 1024 px over 4.8 mm; the manufacturer's pixel
// size 4.65 um reproduces the table (4.69 um does not).
constexpr double kPixel = 4.65e-6;

double Cm(double m) { return std::round(m * 1000.0) / 10.0; }  // to 0.1 cm as printed

TEST(StereoErrorModel, ReproducesSeed001TableI) {
  struct Row {
    double f_m, baseline_m, designation_cm, no_tracking_cm, range2m_cm, drift_per_px_cm;
  };
  // Pancam f = 16 mm, B = 30 cm: 9.7, 18.7, sqrt(0.4^2 + (0.06 N)^2).
  // Navcam f = 6 mm, B = 20 cm: 38.8, 42.0, sqrt(1.6^2 + (0.16 N)^2).
  for (const Row& row : {Row{0.016, 0.30, 9.7, 18.7, 0.4, 0.06}, Row{0.006, 0.20, 38.8, 42.0, 1.6, 0.16}}) {
    const double fp = FocalLengthPixels(row.f_m, kPixel);  // eq. 2
    const ApproachErrorBudget b = ComputeApproachErrorBudget(row.baseline_m, fp, 10.0, 2.0, 1.0, 0.02);
    EXPECT_DOUBLE_EQ(Cm(b.designation_error_m), row.designation_cm);          // eq. 1 at 10 m
    EXPECT_DOUBLE_EQ(Cm(b.tracking_range_error_m), row.range2m_cm);           // eq. 1 at 2 m
    EXPECT_NEAR(b.drift_error_per_px_m * 100.0, row.drift_per_px_cm, 0.005);  // eq. 4, 1 px at 2 m
    // Eq. 3 with the 16 cm navigation error (2 % of 8 m). The seed chains its rounded
    // column-2 value (38.8 -> 42.0; unrounded 38.75 gives 41.9): both are checked.
    EXPECT_DOUBLE_EQ(Cm(std::hypot(Cm(b.designation_error_m) / 100.0, 0.16)), row.no_tracking_cm);
    EXPECT_NEAR(b.no_tracking_error_m * 100.0, row.no_tracking_cm, 0.1);
  }
  // "Even with an extreme 10-pixel drift ... 0.7 cm for pancam and 2.3 cm with navcam":
  // eq. 5 on the table's rounded terms sqrt(0.4^2 + 0.6^2) and sqrt(1.6^2 + 1.6^2).
  const auto pan = ComputeApproachErrorBudget(0.30, FocalLengthPixels(0.016, kPixel), 10.0, 2.0);
  const auto nav = ComputeApproachErrorBudget(0.20, FocalLengthPixels(0.006, kPixel), 10.0, 2.0);
  EXPECT_DOUBLE_EQ(Cm(std::hypot(Cm(pan.tracking_range_error_m), 10 * 0.06) / 100.0), 0.7);
  EXPECT_DOUBLE_EQ(Cm(std::hypot(Cm(nav.tracking_range_error_m), 10 * 0.16) / 100.0), 2.3);
  EXPECT_NEAR(pan.TrackingError(10.0) * 100.0, 0.7, 0.05);
  EXPECT_NEAR(nav.TrackingError(10.0) * 100.0, 2.3, 0.11);  // unrounded: 2.19 cm
  // "a 1-pixel drift at a 2-m target distance results in 0.6-mm ... and 1.6-mm lateral error"
  EXPECT_NEAR(pan.drift_error_per_px_m * 1000.0, 0.6, 0.05);
  EXPECT_NEAR(nav.drift_error_per_px_m * 1000.0, 1.6, 0.05);
}

struct StereoPair {
  PinholeCamera camera;
  CahvCamera left, right;
};

StereoPair RectifiedPair(double baseline_m) {
  StereoPair s;
  s.camera.width_px = 1024;
  s.camera.height_px = 768;
  s.camera.fx = s.camera.fy = FocalLengthPixels(0.006, kPixel);
  s.camera.cx = 511.5;
  s.camera.cy = 383.5;
  s.left = *PinholeToCahv(s.camera, SE3(Mat3::Identity(), Vec3(-baseline_m / 2, 0, 0)));
  s.right = *PinholeToCahv(s.camera, SE3(Mat3::Identity(), Vec3(baseline_m / 2, 0, 0)));
  return s;
}

TEST(Triangulation, ExactRaysGiveTheExactPoint) {
  const StereoPair s = RectifiedPair(0.2);
  const Vec3 p(0.3, -0.2, 6.0);
  const auto t = TriangulatePixels(s.left, s.left.Project(p)->pixel, s.right, s.right.Project(p)->pixel, 0.5);
  ASSERT_TRUE(t) << t.error();
  EXPECT_NEAR((t->point - p).norm(), 0.0, 1e-9);
  EXPECT_NEAR(t->gap_m, 0.0, 1e-9);
}

TEST(Triangulation, CovarianceMatchesMonteCarloAndEquation1) {
  const StereoPair s = RectifiedPair(0.2);
  const Vec3 p(0.0, 0.0, 8.0);
  const double sigma = 0.5;
  const Vec2 pl = s.left.Project(p)->pixel, pr = s.right.Project(p)->pixel;
  const auto t = TriangulatePixels(s.left, pl, s.right, pr, sigma);
  ASSERT_TRUE(t);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, sigma);
  Mat3 sample = Mat3::Zero();
  const int kSamples = 20000;
  for (int i = 0; i < kSamples; ++i) {
    const auto ti = TriangulateMidpoint(*s.left.Unproject(pl + Vec2(n(rng), n(rng))),
                                        *s.right.Unproject(pr + Vec2(n(rng), n(rng))));
    ASSERT_TRUE(ti);
    const Vec3 d = ti->point - p;
    sample += d * d.transpose();
  }
  sample /= kSamples;
  EXPECT_NEAR(std::sqrt(sample(2, 2)) / std::sqrt(t->covariance(2, 2)), 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(sample(0, 0)) / std::sqrt(t->covariance(0, 0)), 1.0, 0.03);
  // Eq. 1 with the disparity sigma of two independent pixels, sqrt(2) sigma.
  const double eq1 = StereoRangeError(8.0, 0.2, s.camera.fx, std::sqrt(2.0) * sigma);
  EXPECT_NEAR(std::sqrt(t->covariance(2, 2)) / eq1, 1.0, 0.01);
}

TEST(Triangulation, ParallelOrBehindRaysFail) {
  EXPECT_FALSE(TriangulateMidpoint(Ray{Vec3(0, 0, 0), Vec3(0, 0, 1)}, Ray{Vec3(1, 0, 0), Vec3(0, 0, 1)}));
  // Diverging rays: their closest points lie behind both origins.
  EXPECT_FALSE(TriangulateMidpoint(Ray{Vec3(0, 0, 0), Vec3(-0.1, 0, 1).normalized()},
                                   Ray{Vec3(1, 0, 0), Vec3(0.1, 0, 1).normalized()}));
}

}  // namespace
}  // namespace homing::core
