// homing's M-estimator weights and MAD scale against ViSP's vpRobust on the same residuals.
#include <gtest/gtest.h>

#include <random>

#include "homing/core/robust_weights.hpp"
#include "homing/visp/oracle.hpp"

namespace {

using homing::core::ComputeRobustWeights;
using homing::core::MEstimator;
using homing::core::MEstimatorParams;
using homing::visp::VispEstimator;

std::vector<double> Residuals(unsigned seed, int n, double outlier_fraction) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> inlier(0.1, 0.02);
  std::uniform_real_distribution<double> outlier(-1.0, 1.0);
  std::bernoulli_distribution is_outlier(outlier_fraction);
  std::vector<double> r(n);
  for (auto& x : r) x = is_outlier(rng) ? outlier(rng) : inlier(rng);
  return r;
}

struct Case {
  MEstimator ours;
  VispEstimator visp;
  double huber_c;
};

TEST(RobustOracle, WeightsAndScaleEqualVpRobust) {
  const Case cases[] = {{MEstimator::kTukey, VispEstimator::kTukey, 1.345},
                        {MEstimator::kHuber, VispEstimator::kHuber, 1.2107},  // ViSP's Huber constant
                        {MEstimator::kCauchy, VispEstimator::kCauchy, 1.345}};
  for (const Case& c : cases) {
    for (int n : {1, 2, 7, 100, 501}) {
      for (double floor : {0.0017, 1e-6, 0.5}) {
        const std::vector<double> r = Residuals(static_cast<unsigned>(n * 31 + int(floor * 1e6)), n, 0.3);
        double visp_mad = 0.0;
        const std::vector<double> w_visp = homing::visp::VispRobustWeights(r, c.visp, floor, &visp_mad);
        MEstimatorParams p;
        p.kind = c.ours;
        p.huber_c = c.huber_c;
        p.scale_floor = floor;
        const auto ours = ComputeRobustWeights(Eigen::Map<const Eigen::VectorXd>(r.data(), n), p);
        ASSERT_NEAR(ours.scale, visp_mad, 1e-12) << "n=" << n << " floor=" << floor;
        for (int i = 0; i < n; ++i) ASSERT_NEAR(ours.weights[i], w_visp[i], 1e-12) << "i=" << i << " n=" << n;
      }
    }
  }
}

TEST(RobustOracle, TukeyRejectsGrossOutliersLikeViSP) {
  std::vector<double> r = Residuals(7, 200, 0.0);
  r[10] = 5.0;
  r[20] = -3.0;
  const std::vector<double> w_visp = homing::visp::VispRobustWeights(r, VispEstimator::kTukey, 0.0017, nullptr);
  const auto ours = ComputeRobustWeights(Eigen::Map<const Eigen::VectorXd>(r.data(), 200), MEstimatorParams{});
  EXPECT_EQ(ours.weights[10], 0.0);
  EXPECT_EQ(ours.weights[20], 0.0);
  EXPECT_EQ(w_visp[10], 0.0);
  EXPECT_EQ(w_visp[20], 0.0);
}

}  // namespace
