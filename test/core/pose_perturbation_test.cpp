// The imperfect start: exact magnitudes, uniform directions, repeatable draws.
#include <gtest/gtest.h>

#include <numbers>

#include "homing/core/pose_perturbation.hpp"
#include "homing/core/so3.hpp"

namespace homing::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(PosePerturbation, ExactMagnitudesInUniformDirections) {
  const SE3 cMo = SE3::FromThetaU(Vec3(0.05, -0.02, 1.56), Vec3(0.2, -0.4, 0.1));
  const InitialPoseError e{.translation_pct = 2.0, .rotation_deg = 3.0, .seed = 7};
  Vec3 mean_t = Vec3::Zero(), mean_axis = Vec3::Zero();
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const SE3 p = PerturbPose(cMo, e, k);
    const Vec3 dt = p.translation() - cMo.translation();
    EXPECT_NEAR(dt.norm() / cMo.translation().norm(), 0.02, 1e-12);
    const Vec3 w = LogSO3(p.rotation() * cMo.rotation().transpose());
    EXPECT_NEAR(w.norm(), 3.0 * kDeg, 1e-12);
    mean_t += dt.normalized() / n, mean_axis += w.normalized() / n;
  }
  // A uniform direction's mean has sigma 1/sqrt(3n) = 0.009 per axis.
  EXPECT_LT(mean_t.norm(), 0.05);
  EXPECT_LT(mean_axis.norm(), 0.05);
}

TEST(PosePerturbation, DrawsAreRepeatableAndDistinct) {
  const SE3 cMo = SE3::FromThetaU(Vec3(0, 0, 1), Vec3::Zero());
  const InitialPoseError e{.translation_pct = 2.0, .rotation_deg = 3.0, .seed = 7};
  const SE3 a = PerturbPose(cMo, e, 3), b = PerturbPose(cMo, e, 3), c = PerturbPose(cMo, e, 4);
  EXPECT_EQ(a.translation(), b.translation());
  EXPECT_EQ(a.rotation(), b.rotation());
  EXPECT_GT((a.translation() - c.translation()).norm(), 1e-6);
  InitialPoseError other = e;
  other.seed = 8;
  EXPECT_GT((PerturbPose(cMo, other, 3).translation() - a.translation()).norm(), 1e-6);
  const SE3 same = PerturbPose(cMo, InitialPoseError{}, 3);  // zero error: the pose itself
  EXPECT_LT((same.translation() - cMo.translation()).norm(), 1e-15);
  EXPECT_TRUE(InitialPoseError{}.IsZero());
  EXPECT_FALSE((InitialPoseError{.translation_pct = -1}.Validate()));
  EXPECT_FALSE((InitialPoseError{.rotation_deg = 200}.Validate()));
  EXPECT_TRUE(e.Validate());
}

}  // namespace
}  // namespace homing::core
