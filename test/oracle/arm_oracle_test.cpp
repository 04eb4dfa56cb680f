// The Viper 850 chain against ViSP's vpViper850, for random joint sets inside the limits:
// forward kinematics fMe and fMc (with a hand-eye transform), the Jacobians eJe and fJe,
// and the joint limits. ViSP writes the Viper's closed-form model; homing builds it from
// its DH table, so agreement to 1e-9 checks the table.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "homing/arm/viper850.hpp"
#include "homing/core/so3.hpp"
#include "homing/visp/oracle.hpp"

namespace homing {
namespace {

TEST(ArmOracle, Viper850KinematicsEqualViSP) {
  const core::SE3 eMc(core::ExpSO3(core::Vec3(0.1, -0.2, 0.3)), core::Vec3(0.01, -0.02, 0.12));
  const arm::SerialChain chain = arm::Viper850(eMc);
  std::mt19937 rng(42);
  double worst_pose = 0, worst_jac = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 6, 1> q;
    for (int i = 0; i < 6; ++i) {
      std::uniform_real_distribution<double> u(chain.joints[i].min_rad, chain.joints[i].max_rad);
      q[i] = u(rng);
    }
    const auto visp = visp::VispViper850(q, eMc.Matrix());
    worst_pose = std::max(worst_pose, (arm::ForwardKinematics(chain, q).Matrix() - visp.fMe).cwiseAbs().maxCoeff());
    worst_pose = std::max(worst_pose, (arm::ToolPose(chain, q).Matrix() - visp.fMc).cwiseAbs().maxCoeff());
    worst_jac = std::max(worst_jac, (arm::EndEffectorJacobian(chain, q) - visp.eJe).cwiseAbs().maxCoeff());
    worst_jac = std::max(worst_jac, (arm::BaseJacobian(chain, q) - visp.fJe).cwiseAbs().maxCoeff());
    if (trial == 0) {
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(chain.joints[i].min_rad, visp.q_min[i], 1e-12) << i;
        EXPECT_NEAR(chain.joints[i].max_rad, visp.q_max[i], 1e-12) << i;
      }
    }
  }
  std::printf("Viper 850 vs vpViper850 over 200 joint sets: pose %.2e, Jacobians %.2e\n", worst_pose, worst_jac);
  EXPECT_LT(worst_pose, 1e-13);  // the precision arm/README.md states
  EXPECT_LT(worst_jac, 1e-13);
}

// The chain the closed loop flies: the Viper on a prismatic rail. ViSP has no rail, so
// the oracle is vpViper850 placed by the rail's own transform rMb = Tz(q0) Rx(-90 deg)
// (its DH row): fMe, fMc and both Jacobians, whose rail column is the rail axis.
TEST(ArmOracle, Viper850OnItsRailEqualsViSPPlacedOnTheRail) {
  const core::SE3 eMc(core::ExpSO3(core::Vec3(0.1, -0.2, 0.3)), core::Vec3(0.01, -0.02, 0.12));
  const double rail_m = 1.6;
  const arm::SerialChain chain = arm::Viper850OnRail(rail_m, eMc);
  ASSERT_EQ(chain.joints.size(), 7u);
  std::mt19937 rng(7);
  double worst_pose = 0, worst_jac = 0;
  for (int trial = 0; trial < 200; ++trial) {
    arm::JointVector q(7);
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> u(chain.joints[i].min_rad, chain.joints[i].max_rad);
      q[i] = u(rng);
    }
    const auto visp = visp::VispViper850(q.tail<6>(), eMc.Matrix());
    const core::SE3 rMb(core::ExpSO3(core::Vec3(-0.5 * std::acos(-1.0), 0, 0)), core::Vec3(0, 0, q[0]));
    const Eigen::Matrix4d rMe = rMb.Matrix() * visp.fMe;
    worst_pose = std::max(worst_pose, (arm::ForwardKinematics(chain, q).Matrix() - rMe).cwiseAbs().maxCoeff());
    worst_pose =
        std::max(worst_pose, (arm::ToolPose(chain, q).Matrix() - rMb.Matrix() * visp.fMc).cwiseAbs().maxCoeff());
    Eigen::Matrix<double, 6, 7> rJe = Eigen::Matrix<double, 6, 7>::Zero();
    rJe(2, 0) = 1.0;  // the carriage moves the arm along the rail's z
    Eigen::Matrix<double, 6, 6> R6 = Eigen::Matrix<double, 6, 6>::Zero();
    R6.topLeftCorner<3, 3>() = R6.bottomRightCorner<3, 3>() = rMb.rotation();
    rJe.rightCols<6>() = R6 * visp.fJe;
    Eigen::Matrix<double, 6, 7> eJe = Eigen::Matrix<double, 6, 7>::Zero();
    eJe.col(0).head<3>() = rMe.topLeftCorner<3, 3>().transpose() * core::Vec3::UnitZ();
    eJe.rightCols<6>() = visp.eJe;
    worst_jac = std::max(worst_jac, (arm::BaseJacobian(chain, q) - rJe).cwiseAbs().maxCoeff());
    worst_jac = std::max(worst_jac, (arm::EndEffectorJacobian(chain, q) - eJe).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(chain.joints[0].min_rad, 0.0);
  EXPECT_EQ(chain.joints[0].max_rad, rail_m);
  std::printf("Viper 850 on its rail vs vpViper850 on Tz Rx: pose %.2e, Jacobians %.2e\n", worst_pose, worst_jac);
  EXPECT_LT(worst_pose, 1e-13);  // the precision arm/README.md states
  EXPECT_LT(worst_jac, 1e-13);
}

}  // namespace
}  // namespace homing
