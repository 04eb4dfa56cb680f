// The CAHV family against mrcal (Debian's libmrcal, an independent implementation of
// Gennery's CAHVOR and CAHVORE) to 1e-6 px, Jacobians against finite differences,
// back-projection round trips, seed 001 eqs. 7-9, and the pinhole <-> CAHV conversions.
#include <gtest/gtest.h>

#include <cmath>

extern "C" {
#include <mrcal/mrcal.h>
}

#include "homing/core/cahv_camera.hpp"
#include "homing/core/camera_conversion.hpp"
#include "test_util.hpp"

namespace homing::core {
namespace {

// A CAHVOR(E) model with orthonormal H', V', A in a random frame; mrcal needs that.
struct Rig {
  Mat3 R;  // columns H', V', A in the reference frame
  Vec3 C;
  double fx, fy, cx, cy;
};

Rig RandomRig(std::mt19937& rng) {
  const Mat3 R = ExpSO3(test::RandomVec3(rng, 1.5));
  return Rig{R, test::RandomVec3(rng, 2.0), 800.0, 810.0, 512.3, 383.7};
}

CahvCamera ToCahv(const Rig& r) {
  CahvCamera m;
  m.width_px = 1024;
  m.height_px = 768;
  m.C = r.C;
  m.A = r.R.col(2);
  m.H = r.fx * r.R.col(0) + r.cx * m.A;
  m.V = r.fy * r.R.col(1) + r.cy * m.A;
  return m;
}

// mrcal's CAHVOR(E) parametrises O in the camera frame as (sin a cos b, sin b, cos a cos b).
Vec3 OpticalAxis(const Rig& r, double alpha, double beta) {
  return r.R * Vec3(std::sin(alpha) * std::cos(beta), std::sin(beta), std::cos(alpha) * std::cos(beta));
}

std::vector<Vec3> PointsInView(const Rig& r, std::mt19937& rng, int n, double half_angle) {
  std::uniform_real_distribution<double> ang(-half_angle, half_angle), depth(0.3, 30.0);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) {
    const double d = depth(rng);
    out.push_back(r.C + r.R * (d * Vec3(std::tan(ang(rng)), std::tan(ang(rng)), 1.0)));
  }
  return out;
}

Vec2 MrcalProject(const char* model_name, const std::vector<double>& intrinsics, const Vec3& p_cam) {
  mrcal_lensmodel_t model;
  EXPECT_TRUE(mrcal_lensmodel_from_name(&model, model_name)) << model_name;
  mrcal_point3_t p;
  p.x = p_cam.x();
  p.y = p_cam.y();
  p.z = p_cam.z();
  mrcal_point2_t q;
  EXPECT_TRUE(mrcal_project(&q, nullptr, nullptr, &p, 1, &model, intrinsics.data()));
  return Vec2(q.x, q.y);
}

TEST(CahvorCamera, ProjectionEqualsMrcal) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const Rig rig = RandomRig(rng);
    const double alpha = 0.02 * (trial - 5), beta = -0.015 * (trial - 4);
    const Vec3 R(0.01 * trial, -0.12, 0.03);
    const CahvorCamera m{ToCahv(rig), OpticalAxis(rig, alpha, beta), R};
    ASSERT_TRUE(m.Validate());
    const std::vector<double> intrinsics{rig.fx, rig.fy, rig.cx, rig.cy, alpha, beta, R.x(), R.y(), R.z()};
    for (const Vec3& P : PointsInView(rig, rng, 100, 0.6)) {
      const auto ours = m.Project(P);
      ASSERT_TRUE(ours);
      const Vec2 theirs = MrcalProject("LENSMODEL_CAHVOR", intrinsics, rig.R.transpose() * (P - rig.C));
      EXPECT_NEAR((ours->pixel - theirs).norm(), 0.0, 1e-6);
    }
  }
}

TEST(CahvoreCamera, ProjectionEqualsMrcalForAllLinearities) {
  std::mt19937 rng(22);
  for (double linearity : {1.0, 0.37, 0.0, -0.4}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Rig rig = RandomRig(rng);
      const double alpha = 0.01 * (trial - 2), beta = 0.02 * (trial - 3);
      const Vec3 R(0.02, -0.08, 0.01), E(0.004 * trial, -0.01, 0.003);
      const CahvoreCamera m{CahvorCamera{ToCahv(rig), OpticalAxis(rig, alpha, beta), R}, E, linearity};
      ASSERT_TRUE(m.Validate());
      const std::vector<double> intrinsics{rig.fx, rig.fy, rig.cx, rig.cy, alpha, beta,
                                           R.x(),  R.y(),  R.z(),  E.x(),  E.y(), E.z()};
      char name[128];
      std::snprintf(name, sizeof(name), "LENSMODEL_CAHVORE_linearity=%.2f", linearity);
      for (Vec3 P : PointsInView(rig, rng, 60, 0.7)) {
        // Gennery's CAHVORE is non-central (the pupil moves with the angle), but
        // mrcal 2.2 normalises the point to unit length before its Newton loop (later
        // mrcal versions do not). On points at unit distance from C the two agree.
        P = rig.C + (P - rig.C).normalized();
        const auto ours = m.Project(P);
        ASSERT_TRUE(ours);
        const Vec2 theirs = MrcalProject(name, intrinsics, rig.R.transpose() * (P - rig.C));
        EXPECT_NEAR((ours->pixel - theirs).norm(), 0.0, 1e-6) << "linearity " << linearity;
      }
    }
  }
}

template <typename Model>
void ExpectJacobianAndRoundTrip(const Model& m, const std::vector<Vec3>& points, double ray_tol) {
  for (const Vec3& P : points) {
    const auto proj = m.Project(P);
    ASSERT_TRUE(proj);
    const Mat23 num = test::NumericJacobian23([&](const Vec3& q) { return m.Project(q)->pixel; }, P, 1e-6);
    EXPECT_NEAR((proj->J_pixel_point - num).norm() / num.norm(), 0.0, 1e-6);
    const auto ray = m.Unproject(proj->pixel);
    ASSERT_TRUE(ray);
    // The point lies on the back-projected ray.
    const Vec3 v = P - ray->origin;
    EXPECT_NEAR((v - v.dot(ray->direction) * ray->direction).norm() / v.norm(), 0.0, ray_tol);
    EXPECT_GT(v.dot(ray->direction), 0.0);
  }
}

TEST(CahvCameras, JacobiansMatchFiniteDifferencesAndUnprojectInvertsProject) {
  std::mt19937 rng(23);
  const Rig rig = RandomRig(rng);
  const auto pts = PointsInView(rig, rng, 80, 0.6);
  CahvCamera skewed = ToCahv(rig);
  skewed.V += 3.0 * rig.R.col(0);  // CAHV need not be orthogonal
  ExpectJacobianAndRoundTrip(skewed, pts, 1e-12);
  const CahvorCamera cahvor{ToCahv(rig), OpticalAxis(rig, 0.03, -0.02), Vec3(0.01, -0.15, 0.04)};
  ExpectJacobianAndRoundTrip(cahvor, pts, 1e-11);
  for (double linearity : {1.0, 0.5, 0.0, -0.3}) {
    const CahvoreCamera cahvore{cahvor, Vec3(0.01, -0.02, 0.005), linearity};
    ExpectJacobianAndRoundTrip(cahvore, pts, 1e-10);
  }
}

TEST(CahvCameras, BehindAndNaN) {
  const CahvCamera m;
  EXPECT_EQ(m.Project(Vec3(0, 0, -2)).error(), ProjectionError::kBehindCamera);
  const CahvorCamera r{m, Vec3::UnitZ(), Vec3(0, 0.1, 0)};
  EXPECT_EQ(r.Project(Vec3(1, 0, -2)).error(), ProjectionError::kBehindCamera);
  EXPECT_EQ(r.Project(Vec3(std::nan(""), 0, 2)).error(), ProjectionError::kNotFinite);
  const CahvoreCamera e{r, Vec3::Zero(), 1.0};
  EXPECT_EQ(e.Project(Vec3(1, 0, -2)).error(), ProjectionError::kOutsideDomain);  // theta > 90 deg at linearity 1
}

TEST(CahvCamera, HorizontalAxisIsSeed001Equation9) {
  // Seed 001 eqs. 7-9: hs = |A x H|, hc = A.H, Hx = (H - hc A) / hs, for non-orthogonal H, V, A.
  std::mt19937 rng(24);
  CahvCamera m = ToCahv(RandomRig(rng));
  m.H += Vec3(3.0, -2.0, 1.0);
  const double hs = m.A.cross(m.H).norm(), hc = m.A.dot(m.H);
  const Vec3 hx = (m.H - hc * m.A) / hs;
  EXPECT_NEAR((m.HorizontalAxis() - hx).norm(), 0.0, 1e-15);
  EXPECT_NEAR(m.HorizontalAxis().norm(), 1.0, 1e-15);
  EXPECT_NEAR(m.HorizontalAxis().dot(m.A), 0.0, 1e-15);
}

TEST(CameraConversion, PinholeToCahvAndBackIsExact) {
  std::mt19937 rng(25);
  PinholeCamera pin;
  pin.width_px = 1024;
  pin.height_px = 768;
  pin.fx = 1290.3;
  pin.fy = 1288.1;
  pin.cx = 511.2;
  pin.cy = 384.9;
  const SE3 wMc = SE3::FromThetaU(test::RandomVec3(rng, 3.0), test::RandomVec3(rng, 1.0));
  const auto cahv = PinholeToCahv(pin, wMc);
  ASSERT_TRUE(cahv);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p_c(u(rng), u(rng), 2.0 + u(rng));
    EXPECT_NEAR((cahv->Project(wMc * p_c)->pixel - *pin.ProjectPoint(p_c)).norm(), 0.0, 1e-9);
  }
  const auto back = CahvToPinhole(*cahv);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->camera.fx, pin.fx, 1e-9);
  EXPECT_NEAR(back->camera.fy, pin.fy, 1e-9);
  EXPECT_NEAR(back->camera.cx, pin.cx, 1e-9);
  EXPECT_NEAR(back->camera.cy, pin.cy, 1e-9);
  EXPECT_TRUE(back->wMc.IsApprox(wMc, 1e-12));
  CahvCamera skewed = *cahv;
  skewed.V += 5.0 * wMc.rotation().col(0);
  EXPECT_FALSE(CahvToPinhole(skewed));
  pin.distortion.p1 = 0.001;
  EXPECT_FALSE(PinholeToCahv(pin, wMc));
}

TEST(CameraConversion, RadialPinholeIsCahvorWithOAlongA) {
  std::mt19937 rng(26);
  PinholeCamera pin;
  pin.distortion.k1 = -0.21;
  pin.distortion.k2 = 0.04;
  const SE3 wMc = SE3::FromThetaU(test::RandomVec3(rng, 1.0), test::RandomVec3(rng, 1.0));
  const auto cahvor = PinholeToCahvor(pin, wMc);
  ASSERT_TRUE(cahvor);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p_c(u(rng), u(rng), 1.0 + u(rng) * 0.5);
    EXPECT_NEAR((cahvor->Project(wMc * p_c)->pixel - *pin.ProjectPoint(p_c)).norm(), 0.0, 1e-9);
  }
  CahvorCamera with_r0 = *cahvor;
  with_r0.R.x() = 0.02;
  const auto back = CahvorToPinhole(with_r0);
  ASSERT_TRUE(back);
  for (int i = 0; i < 50; ++i) {
    const Vec3 p_c(u(rng), u(rng), 1.0 + u(rng) * 0.5);
    EXPECT_NEAR((with_r0.Project(wMc * p_c)->pixel - *back->camera.ProjectPoint(p_c)).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace homing::core
