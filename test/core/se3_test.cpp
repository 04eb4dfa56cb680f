// Property tests of SO(3)/SE(3) (fixed seeds), with ViSP's conventions in mind:
// twists are (v, w) and Exp is the exact exponential.
#include <gtest/gtest.h>

#include <numbers>

#include "homing/core/se3.hpp"
#include "test_util.hpp"

namespace homing::core {
namespace {

using test::RandomVec3;

SE3 RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(0.0, 3.1);
  return SE3::FromThetaU(RandomVec3(rng, 2.0), RandomVec3(rng, 1.0).normalized() * angle(rng));
}

TEST(SO3, ExpLogRoundTripIncludingSmallAndNearPi) {
  std::mt19937 rng(1);
  for (double theta : {0.0, 1e-9, 1e-6, 1e-3, 0.5, 2.0, 2.9, 3.1, std::numbers::pi - 1e-7, std::numbers::pi - 1e-10}) {
    for (int i = 0; i < 20; ++i) {
      const Vec3 w = RandomVec3(rng, 1.0).normalized() * theta;
      const Mat3 R = ExpSO3(w);
      EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0.0, 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      EXPECT_NEAR((LogSO3(R) - w).norm(), 0.0, theta > 3.1 ? 1e-7 : 1e-12) << "theta=" << theta;
    }
  }
}

TEST(SO3, RodriguesMatchesAnAxisRotation) {
  const Mat3 R = ExpSO3(Vec3(0, 0, std::numbers::pi / 2));
  EXPECT_NEAR((R * Vec3(1, 0, 0) - Vec3(0, 1, 0)).norm(), 0.0, 1e-15);
}

TEST(SO3, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (int i = 0; i < 30; ++i) {
    const Vec3 phi = RandomVec3(rng, 1.5);
    const Mat3 Jr = RightJacobianSO3(phi), Jl = LeftJacobianSO3(phi);
    for (int k = 0; k < 3; ++k) {
      Vec3 d = Vec3::Zero();
      d[k] = h;
      // exp(phi + d) = exp(phi) exp(Jr d)  and  = exp(Jl d) exp(phi)
      const Vec3 right =
          (LogSO3(ExpSO3(phi).transpose() * ExpSO3(phi + d)) - LogSO3(ExpSO3(phi).transpose() * ExpSO3(phi - d))) /
          (2 * h);
      const Vec3 left =
          (LogSO3(ExpSO3(phi + d) * ExpSO3(phi).transpose()) - LogSO3(ExpSO3(phi - d) * ExpSO3(phi).transpose())) /
          (2 * h);
      EXPECT_NEAR((right - Jr.col(k)).norm(), 0.0, 1e-8);
      EXPECT_NEAR((left - Jl.col(k)).norm(), 0.0, 1e-8);
    }
    EXPECT_NEAR((LeftJacobianInverseSO3(phi) * Jl - Mat3::Identity()).norm(), 0.0, 1e-12);
  }
}

TEST(SE3, ExpLogRoundTripAndIdentities) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const SE3 a = RandomPose(rng), b = RandomPose(rng), c = RandomPose(rng);
    EXPECT_TRUE(SE3::Exp(a.Log()).IsApprox(a, 1e-10));
    EXPECT_TRUE((a * a.Inverse()).IsApprox(SE3::Identity(), 1e-12));
    EXPECT_TRUE(((a * b) * c).IsApprox(a * (b * c), 1e-12));
    // Adj(a) Adj(b) = Adj(ab)
    EXPECT_NEAR((a.Adjoint() * b.Adjoint() - (a * b).Adjoint()).norm(), 0.0, 1e-11);
    // a Exp(xi) a^-1 = Exp(Adj(a) xi)
    const Twist xi = (Twist() << RandomVec3(rng, 0.5), RandomVec3(rng, 0.5)).finished();
    EXPECT_TRUE((a * SE3::Exp(xi) * a.Inverse()).IsApprox(SE3::Exp(a.Adjoint() * xi), 1e-11));
    // Act = R p + t
    const Vec3 p = RandomVec3(rng, 3.0);
    EXPECT_NEAR((a.Act(p) - (a.rotation() * p + a.translation())).norm(), 0.0, 1e-14);
  }
}

TEST(SE3, ExpOfPureTranslationAndOfRotationAboutAnOffsetAxis) {
  EXPECT_TRUE(SE3::Exp((Twist() << 1, 2, 3, 0, 0, 0).finished()).IsApprox(SE3(Mat3::Identity(), Vec3(1, 2, 3))));
  // A screw of pi about z with v = (0, -1, 0)... = rotation about the axis through (1, 0, 0).
  // Twist for rotation w about a point q: v = -w x q.
  const Vec3 w(0, 0, std::numbers::pi), q(1, 0, 0);
  const SE3 T = SE3::Exp((Twist() << -w.cross(q), w).finished());
  EXPECT_NEAR((T * Vec3(0, 0, 0) - Vec3(2, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T * q - q).norm(), 0.0, 1e-12);
}

TEST(SE3, RightJacobianOfExpMatchesFiniteDifferences) {
  std::mt19937 rng(4);
  const double h = 1e-6;
  for (int i = 0; i < 30; ++i) {
    const Twist xi = (Twist() << RandomVec3(rng, 1.0), RandomVec3(rng, 1.2)).finished();
    Mat6 J;
    const SE3 T = SE3::Exp(xi, &J);
    for (int k = 0; k < 6; ++k) {
      Twist d = Twist::Zero();
      d[k] = h;
      const Twist num = ((T.Inverse() * SE3::Exp(xi + d)).Log() - (T.Inverse() * SE3::Exp(xi - d)).Log()) / (2 * h);
      EXPECT_NEAR((num - J.col(k)).norm(), 0.0, 1e-7) << "k=" << k;
    }
  }
}

TEST(SE3, ActJacobianIsTheLeftPerturbation) {
  std::mt19937 rng(5);
  const SE3 T = RandomPose(rng);
  const Vec3 p = RandomVec3(rng, 2.0);
  Eigen::Matrix<double, 3, 6> J;
  T.Act(p, &J);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Twist d = Twist::Zero();
    d[k] = h;
    const Vec3 num = ((SE3::Exp(d) * T) * p - (SE3::Exp(-d) * T) * p) / (2 * h);
    EXPECT_NEAR((num - J.col(k)).norm(), 0.0, 1e-8);
  }
}

TEST(SE3, InterpolationEndpointsAndMidpoint) {
  std::mt19937 rng(6);
  const SE3 a = RandomPose(rng), b = RandomPose(rng);
  EXPECT_TRUE(Interpolate(a, b, 0.0).IsApprox(a, 1e-12));
  EXPECT_TRUE(Interpolate(a, b, 1.0).IsApprox(b, 1e-10));
  const SE3 m = Interpolate(a, b, 0.5);
  EXPECT_TRUE((m * (a.Inverse() * m)).IsApprox(b, 1e-10));  // equal halves of the geodesic
  const SE3 d = InterpolateDecoupled(a, b, 0.25);
  EXPECT_NEAR((d.translation() - (0.75 * a.translation() + 0.25 * b.translation())).norm(), 0.0, 1e-12);
  EXPECT_NEAR(RotationAngleBetween(a.rotation(), d.rotation()), 0.25 * RotationAngleBetween(a.rotation(), b.rotation()),
              1e-10);
}

TEST(SE3, FromMatrixRejectsBadInput) {
  Mat4 M = SE3::FromThetaU(Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3)).Matrix();
  EXPECT_TRUE(SE3::FromMatrix(M));
  Mat4 scaled = M;
  scaled.topLeftCorner<3, 3>() *= 1.01;
  EXPECT_FALSE(SE3::FromMatrix(scaled));
  Mat4 nan = M;
  nan(1, 3) = std::nan("");
  EXPECT_NE(SE3::FromMatrix(nan).error().find("non-finite"), std::string::npos);
  Mat4 reflect = M;
  reflect.col(0) *= -1.0;
  EXPECT_FALSE(SE3::FromMatrix(reflect));
}

}  // namespace
}  // namespace homing::core
