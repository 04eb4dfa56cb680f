// The Viper 850 chain against ViSP's vpViper850, for random joint sets inside the limits:
// forward kinematics fMe and fMc (with a hand-eye transform), the Jacobians eJe and fJe,
// and the joint limits. ViSP writes the Viper's closed-form model; homing builds it from
// its DH table, so agreement to 1e-9 checks the table.
#include <gtest/gtest.h>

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
  EXPECT_LT(worst_pose, 1e-9);
  EXPECT_LT(worst_jac, 1e-9);
}

}  // namespace
}  // namespace homing
