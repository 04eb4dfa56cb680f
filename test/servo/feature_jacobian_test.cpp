// Every visual feature's interaction matrix against a central finite difference of the
// feature itself, on random poses (fixed seed): the camera moving with twist v (camera
// frame) for a time h is c'Mo = exp(-v h) cMo, i.e. cMc' = exp(v h), so ds/dt = L v.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "homing/core/so3.hpp"
#include "homing/servo/features.hpp"

namespace homing::servo {
namespace {

core::SE3 RandomPose(std::mt19937& rng, double depth_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const core::Vec3 tu(0.6 * u(rng), 0.6 * u(rng), 0.6 * u(rng));
  return core::SE3(core::ExpSO3(tu), core::Vec3(0.1 * u(rng), 0.1 * u(rng), depth_m + 0.2 * u(rng)));
}

// max |FD - L| over the six twist directions, relative to max(1, |L column|).
template <typename Value, typename Interaction>
double WorstError(Value value_after, const Interaction& L) {
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) {
    const core::Twist v = core::Twist::Unit(k);
    const Eigen::VectorXd fd = (value_after(v * h) - value_after(-v * h)) / (2 * h);
    worst = std::max(worst, (fd - L.col(k)).cwiseAbs().maxCoeff() / std::max(1.0, L.col(k).cwiseAbs().maxCoeff()));
  }
  return worst;
}

TEST(FeatureJacobian, EveryInteractionMatrixEqualsFiniteDifferences) {
  std::mt19937 rng(11);
  double worst_point = 0, worst_tu = 0, worst_t = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const core::SE3 cMo = RandomPose(rng, 0.6), cdMo = RandomPose(rng, 0.3);
    const core::Vec3 p_o(0.02, -0.01, 0.03);
    const ImagePointFeature point = ImagePointFeature::FromCameraPoint(cMo * p_o);
    worst_point = std::max(worst_point, WorstError(
                                            [&](const core::Twist& d) -> Eigen::VectorXd {
                                              const core::SE3 moved = core::SE3::Exp(-d) * cMo;
                                              return ImagePointFeature::FromCameraPoint(moved * p_o).value();
                                            },
                                            point.Interaction()));
    const core::SE3 cdMc = cdMo * cMo.Inverse();
    auto cdMc_after = [&](const core::Twist& d) { return cdMc * core::SE3::Exp(d); };
    worst_tu = std::max(worst_tu, WorstError(
                                      [&](const core::Twist& d) -> Eigen::VectorXd {
                                        return ThetaUFeature::FromPoses(cdMc_after(d)).theta_u;
                                      },
                                      ThetaUFeature::FromPoses(cdMc).Interaction()));
    worst_t = std::max(worst_t, WorstError(
                                    [&](const core::Twist& d) -> Eigen::VectorXd {
                                      return TranslationFeature::FromPoses(cdMc_after(d)).t;
                                    },
                                    TranslationFeature::FromPoses(cdMc).Interaction()));
  }
  std::printf("interaction matrices vs finite differences (100 poses): point %.2e, theta-u %.2e, translation %.2e\n",
              worst_point, worst_tu, worst_t);
  EXPECT_LT(worst_point, 1e-7);
  EXPECT_LT(worst_tu, 1e-7);
  EXPECT_LT(worst_t, 1e-7);
}

}  // namespace
}  // namespace homing::servo
