// Serial-chain kinematics against finite differences and against their own contracts:
// Jacobians, damped least squares at and near singularities, velocity saturation that
// keeps the direction, joint limits, inverse kinematics, and the pan/tilt mast.
#include <gtest/gtest.h>

#include <random>

#include "homing/arm/mast_pointing.hpp"
#include "homing/arm/velocity_control.hpp"
#include "homing/arm/viper850.hpp"
#include "homing/core/so3.hpp"

namespace homing::arm {
namespace {

const core::SE3 kEmc(core::ExpSO3(core::Vec3(0.2, 0.1, -1.5)), core::Vec3(-0.045, 0.001, 0.07));

JointVector RandomJoints(const SerialChain& c, std::mt19937& rng, double inset = 0.1) {
  JointVector q(c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    const double span = c.joints[i].max_rad - c.joints[i].min_rad;
    std::uniform_real_distribution<double> u(c.joints[i].min_rad + inset * span, c.joints[i].max_rad - inset * span);
    q[i] = u(rng);
  }
  return q;
}

TEST(SerialChain, JacobiansEqualFiniteDifferences) {
  std::mt19937 rng(3);
  for (const SerialChain& chain : {Viper850(kEmc), Viper850OnRail(2.0, kEmc), PanTiltMast()}) {
    for (int trial = 0; trial < 50; ++trial) {
      const JointVector q = RandomJoints(chain, rng);
      const Jacobian Jt = ToolJacobian(chain, q), Jb = BaseJacobian(chain, q);
      const core::SE3 T0 = ToolPose(chain, q), E0 = ForwardKinematics(chain, q);
      for (int i = 0; i < chain.dof(); ++i) {
        const double h = 1e-6;
        JointVector qp = q, qm = q;
        qp[i] += h, qm[i] -= h;
        // Tool twist in the tool frame: log(T0^-1 T(q + h e_i)) / h.
        const core::Twist dt =
            ((T0.Inverse() * ToolPose(chain, qp)).Log() - (T0.Inverse() * ToolPose(chain, qm)).Log()) / (2 * h);
        EXPECT_LT((dt - Jt.col(i)).norm(), 1e-7) << chain.name << " joint " << i;
        // Base frame: linear velocity of e's origin, angular velocity in f.
        const core::Vec3 dp =
            (ForwardKinematics(chain, qp).translation() - ForwardKinematics(chain, qm).translation()) / (2 * h);
        const core::Vec3 dw = core::LogSO3(ForwardKinematics(chain, qp).rotation() * E0.rotation().transpose()) / h;
        EXPECT_LT((dp - Jb.col(i).head<3>()).norm(), 1e-7) << chain.name << " joint " << i;
        EXPECT_LT((dw - Jb.col(i).tail<3>()).norm(), 1e-5) << chain.name << " joint " << i;
      }
    }
  }
}

TEST(VelocityControl, ReachesTheCommandedTwistAwayFromSingularities) {
  const SerialChain chain = Viper850(kEmc);
  JointVector q(6);
  q << 0.1, -1.2, 2.2, 0.3, 0.8, -0.2;
  core::Twist v;
  v << 0.02, -0.01, 0.03, 0.05, -0.02, 0.04;
  const JointCommand cmd = ToolTwistToJointVelocities(chain, q, v);
  EXPECT_EQ(cmd.damping, 0.0);
  EXPECT_EQ(cmd.saturation_scale, 1.0);
  EXPECT_LT((ToolJacobian(chain, q) * cmd.qdot - v).norm(), 1e-12);
}

TEST(VelocityControl, DampsAtTheWristSingularityAndSaturatesAlongTheSameDirection) {
  const SerialChain chain = Viper850(kEmc, 0.2);
  JointVector q(6);
  q << 0.1, -1.2, 2.2, 0.3, 1e-5, -0.2;  // q5 = 0: joints 4 and 6 aligned
  core::Twist v;
  v << 0.02, -0.01, 0.03, 0.05, -0.02, 0.04;
  const JointCommand cmd = ToolTwistToJointVelocities(chain, q, v);
  EXPECT_LT(cmd.min_singular_value, 1e-3);
  EXPECT_GT(cmd.damping, 0.04);
  ASSERT_TRUE(cmd.qdot.allFinite());
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(cmd.qdot[i]), chain.joints[i].max_velocity_rad_s + 1e-12) << i;
  // A large command is scaled uniformly: the joint velocities keep their direction.
  q[4] = 0.8;
  const JointCommand small = ToolTwistToJointVelocities(chain, q, v);
  const JointCommand large = ToolTwistToJointVelocities(chain, q, 50.0 * v);
  EXPECT_LT(large.saturation_scale, 1.0);
  EXPECT_LT((large.qdot.normalized() - small.qdot.normalized()).norm(), 1e-9);
}

TEST(VelocityControl, NeverCrossesAJointLimit) {
  const SerialChain chain = Viper850(kEmc);
  JointVector q(6);
  q << 0.1, -1.2, 2.2, 0.3, 0.8, -0.2;
  // Push joint 2 (range -190..45 deg) hard against its upper limit for 10 s.
  core::Twist v = core::Twist::Zero();
  int violations = 0;
  for (int k = 0; k < 150; ++k) {
    JointVector push = JointVector::Zero(6);
    push[1] = 1.0;
    const Jacobian J = ToolJacobian(chain, q);
    v = J * push;  // the twist that drives joint 2 up
    const JointCommand cmd = ToolTwistToJointVelocities(chain, q, v);
    std::vector<int> clamped;
    q = IntegrateJoints(chain, q, cmd.qdot, 1.0 / 15.0, &clamped);
    violations += static_cast<int>(chain.JointsOutsideLimits(q).size());
  }
  EXPECT_EQ(violations, 0);
  EXPECT_GT(q[1], chain.joints[1].max_rad - 0.1 * (chain.joints[1].max_rad - chain.joints[1].min_rad));
}

TEST(InverseKinematics, RoundTripsRandomReachablePoses) {
  const SerialChain chain = Viper850(kEmc);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const JointVector q = RandomJoints(chain, rng, 0.2);
    JointVector seed = q;
    for (int i = 0; i < 6; ++i) seed[i] += 0.15 * (i % 2 ? 1 : -1);
    const auto solved = InverseKinematics(chain, ToolPose(chain, q), seed);
    ASSERT_TRUE(solved) << solved.error();
    EXPECT_TRUE(ToolPose(chain, *solved).IsApprox(ToolPose(chain, q), 1e-8));
  }
  EXPECT_FALSE(InverseKinematics(chain, core::SE3(core::Mat3::Identity(), core::Vec3(3, 0, 0)), JointVector::Zero(6)));
}

TEST(JointLimitMargin, IsTheClosestJointsDistanceToALimitOverItsRange) {
  const SerialChain chain = Viper850(kEmc);
  JointVector q(6);
  for (int i = 0; i < 6; ++i) q[i] = 0.5 * (chain.joints[i].min_rad + chain.joints[i].max_rad);
  EXPECT_NEAR(JointLimitMargin(chain, q), 0.5, 1e-12);
  const DhJoint& j2 = chain.joints[2];
  q[2] = j2.max_rad - 0.1 * (j2.max_rad - j2.min_rad);
  EXPECT_NEAR(JointLimitMargin(chain, q), 0.1, 1e-12);
  q[2] = j2.min_rad - 0.05 * (j2.max_rad - j2.min_rad);
  EXPECT_NEAR(JointLimitMargin(chain, q), -0.05, 1e-12);
}

// One pose, several arm configurations: from a set of seeds the solver keeps the solution
// with the most room to the joint limits, and it still reaches the pose.
TEST(InverseKinematics, OfSeveralSeedsKeepsTheSolutionFarthestFromTheLimits) {
  const SerialChain chain = Viper850(kEmc);
  std::mt19937 rng(5);
  int choices_mattered = 0;  // trials where the first seed's solution was not the best
  for (int trial = 0; trial < 10; ++trial) {
    const core::SE3 goal = ToolPose(chain, RandomJoints(chain, rng, 0.2));
    std::vector<JointVector> seeds;
    double best_margin = -1.0, first_margin = -1.0;
    for (int k = -3; k <= 3; ++k) {
      JointVector seed(6);
      seed << k * 0.785, -1.2, 0.3, 0.0, 0.8, 0.0;
      seeds.push_back(seed);
      if (const auto q = InverseKinematics(chain, goal, seed)) {
        best_margin = std::max(best_margin, JointLimitMargin(chain, *q));
        if (k == -3) first_margin = JointLimitMargin(chain, *q);
      }
    }
    choices_mattered += first_margin < best_margin - 1e-6;
    const auto q = InverseKinematics(chain, goal, seeds);
    if (best_margin < 0) {
      EXPECT_FALSE(q);
      continue;
    }
    ASSERT_TRUE(q) << q.error();
    EXPECT_TRUE(ToolPose(chain, *q).IsApprox(goal, 1e-8));
    EXPECT_DOUBLE_EQ(JointLimitMargin(chain, *q), best_margin);
  }
  EXPECT_GE(choices_mattered, 3);
  EXPECT_FALSE(InverseKinematics(chain, core::SE3(core::Mat3::Identity(), core::Vec3(3, 0, 0)),
                                 std::vector<JointVector>{JointVector::Zero(6), JointVector::Constant(6, 0.5)}));
}

TEST(PanTiltMast, PointsAlongXAtZeroAndPansAndTilts) {
  const SerialChain mast = PanTiltMast(1.5, 0.1);
  const core::SE3 T = ToolPose(mast, JointVector::Zero(2));
  EXPECT_TRUE(T.rotation().col(2).isApprox(core::Vec3(1, 0, 0), 1e-12));   // optical axis along +x
  EXPECT_TRUE(T.rotation().col(1).isApprox(core::Vec3(0, 0, -1), 1e-12));  // image y down
  EXPECT_TRUE(T.translation().isApprox(core::Vec3(0.1, 0, 1.5), 1e-12));
  JointVector q(2);
  q << 0.5, 0.3;  // pan left 0.5 rad, tilt 0.3 rad down
  const core::Vec3 axis = ToolPose(mast, q).rotation().col(2);
  EXPECT_NEAR(std::atan2(axis.y(), axis.x()), 0.5, 1e-12);
  EXPECT_NEAR(std::asin(-axis.z()), 0.3, 1e-12);
}

// Seed 000 "Point Mast": with a misaligned, offset camera the precise solution puts the
// target on the optical axis (the principal point of a navcam), the simple one misses by
// about the misalignment.
TEST(MastPointing, PreciseSolutionCentresTheTargetDespiteMisalignment) {
  MastRig rig{PanTiltMast(1.5, 0.1),
              core::SE3(core::ExpSO3(core::Vec3(0.4, -0.8, 0.3) * core::kDeg), core::Vec3(-0.1, 0.02, 0.03))};
  const double f_px = 0.006 / 4.65e-6;
  for (const core::Vec3& target : {core::Vec3(10, 1.7, 0.1), core::Vec3(2.2, -0.5, 0.0), core::Vec3(5, 3, 0.4)}) {
    const auto precise = PointMastPrecise(rig, target, 1.5);
    ASSERT_TRUE(precise) << precise.error();
    const core::Vec3 p_c = rig.rMc(*precise).Inverse() * target;
    EXPECT_LT(f_px * p_c.head<2>().norm() / p_c.z(), 1e-6);  // pixels off the principal point
    const core::Vec3 q_c = rig.rMc(PointMastSimple(target, 1.5)).Inverse() * target;
    const double simple_px = f_px * q_c.head<2>().norm() / q_c.z();
    EXPECT_GT(simple_px, 10.0);  // the misalignment alone is ~0.9 deg = 20 px
  }
  // An aligned camera on the axes: the two agree.
  const MastRig aligned{PanTiltMast(1.5, 0.0), core::SE3()};
  const auto a = PointMastPrecise(aligned, core::Vec3(6, 2, 0.2), 1.5);
  ASSERT_TRUE(a);
  const MastAngles s = PointMastSimple(core::Vec3(6, 2, 0.2), 1.5);
  EXPECT_NEAR(a->pan_rad, s.pan_rad, 1e-9);
  EXPECT_NEAR(a->tilt_rad, s.tilt_rad, 1e-9);
}

}  // namespace
}  // namespace homing::arm
