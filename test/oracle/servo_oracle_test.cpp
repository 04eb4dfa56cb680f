// homing's servo laws against ViSP's vpServo, on random current and desired poses: the
// interaction matrices, the error and the control output of the 2 1/2 D law of seed 004
// (vpFeaturePoint, vpFeatureThetaU(cdRc).selectTUz(), vpFeatureTranslation(cdMc)), of PBVS
// and of IBVS on four points.
#include <gtest/gtest.h>

#include <random>

#include "homing/core/so3.hpp"
#include "homing/servo/servo_law.hpp"
#include "homing/visp/oracle.hpp"

namespace homing {
namespace {

core::SE3 RandomPose(std::mt19937& rng, double distance) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const core::Vec3 tu(0.4 * u(rng), 0.4 * u(rng), 1.2 * u(rng));
  return core::SE3(core::ExpSO3(tu), core::Vec3(0.1 * u(rng), 0.1 * u(rng), distance * (1.0 + 0.3 * u(rng))));
}

TEST(ServoOracle, InteractionMatricesAndControlEqualViSP) {
  std::mt19937 rng(5);
  const core::Vec3 centre(0.0, 0.0, 0.0);
  const std::vector<core::Vec3> square = {{-0.05, -0.05, 0}, {0.05, -0.05, 0}, {0.05, 0.05, 0.01}, {-0.05, 0.05, 0}};
  double worst_L = 0, worst_e = 0, worst_v = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const core::SE3 cMo = RandomPose(rng, 0.6), cdMo = RandomPose(rng, 0.2);
    const double lambda = 0.4;
    for (int kind = 0; kind < 3; ++kind) {
      const servo::Gain g = servo::Gain::Constant(lambda);
      const servo::ServoOutput ours = kind == 0   ? servo::TwoHalfDServo(cMo, cdMo, centre, g)
                                      : kind == 1 ? servo::PositionBasedServo(cMo, cdMo, g)
                                                  : servo::ImageBasedServo(cMo, cdMo, square, g);
      std::vector<Eigen::Vector3d> pts =
          kind == 0 ? std::vector<Eigen::Vector3d>{centre} : std::vector<Eigen::Vector3d>(square.begin(), square.end());
      const auto visp = visp::VispServo(kind, cMo.Matrix(), cdMo.Matrix(), pts, lambda);
      ASSERT_EQ(ours.L.rows(), visp.L.rows()) << kind;
      worst_L = std::max(worst_L, (ours.L - visp.L).cwiseAbs().maxCoeff());
      worst_e = std::max(worst_e, (ours.error - visp.error).cwiseAbs().maxCoeff());
      worst_v = std::max(worst_v, (ours.v - visp.v).cwiseAbs().maxCoeff());
    }
  }
  std::printf("vs vpServo over 100 pose pairs x 3 laws: L %.2e, e %.2e, v %.2e\n", worst_L, worst_e, worst_v);
  // The precision servo/README.md states: L and e to rounding, v through the pseudo-inverse.
  EXPECT_LT(worst_L, 1e-14);
  EXPECT_LT(worst_e, 1e-14);
  EXPECT_LT(worst_v, 1e-11);
}

}  // namespace
}  // namespace homing
