// The calibration a tracker is told: exact parameter changes, pinhole only.
#include <gtest/gtest.h>

#include "homing/core/cahv_camera.hpp"
#include "homing/core/calibration_error.hpp"

namespace homing::core {
namespace {

TEST(CalibrationError, ScalesFocalShiftsPrincipalPointAndScalesK1) {
  PinholeCamera truth;
  truth.fx = 870.0, truth.fy = 868.0, truth.cx = 320.2, truth.cy = 241.7;
  truth.distortion.k1 = -0.12, truth.distortion.k2 = 0.05;
  const CalibrationError e{.focal_pct = 0.5, .principal_point_px = Vec2(2.0, -1.0), .k1_pct = 10.0};
  const auto told = WithCalibrationError(Camera(truth), e);
  ASSERT_TRUE(told) << told.error();
  const auto* p = told->As<PinholeCamera>();
  ASSERT_NE(p, nullptr);
  EXPECT_DOUBLE_EQ(p->fx, 870.0 * 1.005);
  EXPECT_DOUBLE_EQ(p->fy, 868.0 * 1.005);
  EXPECT_DOUBLE_EQ(p->cx, 322.2);
  EXPECT_DOUBLE_EQ(p->cy, 240.7);
  EXPECT_DOUBLE_EQ(p->distortion.k1, -0.132);
  EXPECT_DOUBLE_EQ(p->distortion.k2, 0.05);  // the other terms as calibrated
  // A point on the optical axis of the true camera lands 2 px right, 1 px up of it.
  const Vec2 px_true = *Camera(truth).ProjectPoint(Vec3(0, 0, 1));
  EXPECT_NEAR((*told->ProjectPoint(Vec3(0, 0, 1)) - px_true - Vec2(2.0, -1.0)).norm(), 0.0, 1e-12);
}

TEST(CalibrationError, ZeroLeavesAnyCameraAndOthersNeedAPinhole) {
  const Camera cahv(CahvCamera{});
  EXPECT_TRUE(WithCalibrationError(cahv, {}));
  EXPECT_FALSE(WithCalibrationError(cahv, {.focal_pct = 0.5}));
  EXPECT_FALSE(WithCalibrationError(Camera(PinholeCamera{}), {.focal_pct = 80.0}));
  EXPECT_FALSE(WithCalibrationError(Camera(PinholeCamera{}), {.principal_point_px = Vec2(NAN, 0)}));
}

}  // namespace
}  // namespace homing::core
