// M-estimators and IRLS: weight functions by value, MAD scale, and robust fits that
// recover ground truth through gross outliers (a line, and a 6-DOF pose on SE(3)).
#include <gtest/gtest.h>

#include <random>

#include "homing/core/irls.hpp"
#include "homing/core/robust_weights.hpp"
#include "homing/core/se3.hpp"
#include "test_util.hpp"

namespace homing::core {
namespace {

TEST(MEstimator, WeightFunctionsByValue) {
  EXPECT_DOUBLE_EQ(MEstimatorWeight(MEstimator::kTukey, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(MEstimatorWeight(MEstimator::kTukey, 0.5), 0.5625);  // (1 - 0.25)^2
  EXPECT_DOUBLE_EQ(MEstimatorWeight(MEstimator::kTukey, 1.0001), 0.0);
  EXPECT_DOUBLE_EQ(MEstimatorWeight(MEstimator::kHuber, 0.9), 1.0);
  EXPECT_DOUBLE_EQ(MEstimatorWeight(MEstimator::kHuber, -4.0), 0.25);
  EXPECT_DOUBLE_EQ(MEstimatorWeight(MEstimator::kCauchy, 2.0), 0.2);
}

TEST(MEstimator, MadScaleOfKnownData) {
  Eigen::VectorXd r(5);
  r << 1.0, 2.0, 3.0, 4.0, 100.0;  // median 3, |r - 3| = 2 1 0 1 97 -> median 1
  EXPECT_DOUBLE_EQ(MadScale(r, 1e-9), 1.4826);
  EXPECT_DOUBLE_EQ(MadScale(Eigen::VectorXd::Zero(10), 0.25), 0.25);  // floor
  Eigen::VectorXd even(4);
  even << 4.0, 1.0, 3.0, 2.0;
  EXPECT_DOUBLE_EQ(LowerMedian(even), 2.0);  // ViSP's ceil(n/2) - 1
}

TEST(MEstimator, NonFiniteResidualsGetZeroWeightAndDoNotPoisonTheScale) {
  Eigen::VectorXd r(6);
  r << 0.1, -0.1, 0.05, std::nan(""), 0.0, INFINITY;
  const RobustWeights w = ComputeRobustWeights(r, MEstimatorParams{});
  EXPECT_TRUE(std::isfinite(w.scale));
  EXPECT_EQ(w.weights[3], 0.0);
  EXPECT_EQ(w.weights[5], 0.0);
  EXPECT_GT(w.weights[0], 0.0);
}

// y = a x + b with 30 % gross outliers.
struct LineFit {
  using State = Eigen::Vector2d;
  Eigen::VectorXd x, y;
  void Evaluate(const State& s, Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
    r = (s[0] * x.array() + s[1] - y.array()).matrix();
    J.resize(x.size(), 2);
    J.col(0) = x;
    J.col(1).setOnes();
  }
  State Retract(const State& s, const Eigen::VectorXd& d) const { return s + d; }
};

TEST(Irls, RobustLineFitIgnoresOutliersWhereLeastSquaresDoesNot) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> wild(-20.0, 20.0);
  LineFit p;
  const int n = 200;
  p.x.resize(n);
  p.y.resize(n);
  for (int i = 0; i < n; ++i) {
    p.x[i] = -5.0 + 10.0 * i / (n - 1);
    p.y[i] = (i % 10 < 3) ? wild(rng) : 1.7 * p.x[i] - 0.4 + noise(rng);
  }
  IrlsOptions opts;
  for (MEstimator kind : {MEstimator::kTukey, MEstimator::kCauchy, MEstimator::kHuber}) {
    opts.estimator.kind = kind;
    const auto fit = SolveIrls(p, LineFit::State(0.0, 0.0), opts);
    EXPECT_TRUE(fit.converged);
    const double tol = kind == MEstimator::kHuber ? 0.05 : 0.005;  // Huber never rejects, only down-weights
    EXPECT_NEAR(fit.x[0], 1.7, tol);
    EXPECT_NEAR(fit.x[1], -0.4, tol);
  }
  IrlsOptions ls = opts;
  ls.robust = false;
  const auto plain = SolveIrls(p, LineFit::State(0.0, 0.0), ls);
  EXPECT_GT(std::abs(plain.x[0] - 1.7) + std::abs(plain.x[1] + 0.4), 0.05);
}

// cMo from 3D points and their exact normalised projections, left perturbation on SE(3).
struct PoseFromPoints {
  using State = SE3;
  std::vector<Vec3> p_o;
  std::vector<Vec2> xy;
  void Evaluate(const State& cMo, Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
    const auto n = static_cast<Eigen::Index>(p_o.size());
    r.resize(2 * n);
    J.resize(2 * n, 6);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Matrix<double, 3, 6> J_pc;
      const Vec3 pc = cMo.Act(p_o[i], &J_pc);
      const double iz = 1.0 / pc.z();
      r.segment<2>(2 * i) = Vec2(pc.x() * iz, pc.y() * iz) - xy[i];
      Mat23 J_xy;
      J_xy << iz, 0, -pc.x() * iz * iz, 0, iz, -pc.y() * iz * iz;
      J.middleRows<2>(2 * i) = J_xy * J_pc;
    }
  }
  State Retract(const State& cMo, const Eigen::VectorXd& d) const { return SE3::Exp(d) * cMo; }
};

TEST(Irls, RecoversAPoseOnSE3ThroughOutliers) {
  std::mt19937 rng(8);
  const SE3 truth = SE3::FromThetaU(Vec3(0.1, -0.05, 1.5), Vec3(0.3, -0.2, 0.1));
  PoseFromPoints p;
  for (int i = 0; i < 80; ++i) {
    const Vec3 po = test::RandomVec3(rng, 0.3);
    const Vec3 pc = truth * po;
    p.p_o.push_back(po);
    Vec2 xy(pc.x() / pc.z(), pc.y() / pc.z());
    if (i % 7 == 0) {  // 12 % gross outliers, 0.05 to 0.2 (normalised units) off
      // Gross in both coordinates: each residual component is weighted on its own.
      const Vec2 dir(rng() % 2 ? 1.0 : -1.0, rng() % 2 ? 1.0 : -1.0);
      xy += (0.05 + 0.15 * std::abs(test::RandomVec3(rng, 1.0).x())) * dir;
    }
    p.xy.push_back(xy);
  }
  const SE3 start = SE3::Exp((Twist() << 0.05, -0.03, 0.1, 0.05, 0.04, -0.06).finished()) * truth;
  for (bool lm : {true, false}) {
    IrlsOptions opts;
    opts.levenberg_marquardt = lm;
    const auto fit = SolveIrls(p, start, opts);
    const PoseError e = PoseDifference(fit.x, truth);
    EXPECT_LT(e.translation_m, 1e-9) << "lm=" << lm;
    EXPECT_LT(e.rotation_rad, 1e-9) << "lm=" << lm;
    EXPECT_EQ(fit.weights[0], 0.0);  // point 0 is an outlier
    EXPECT_EQ(fit.normal_matrix.rows(), 6);
  }
}

TEST(Irls, ReportedCovarianceMatchesTheMonteCarloSpread) {
  // The same line, Gaussian noise only: the spread of the estimates over many noise
  // draws must match scale^2 (J^T W J)^-1 reported by a single solve.
  const int n = 100, trials = 400;
  const double sigma = 0.05;
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0.0, sigma);
  LineFit p;
  p.x = Eigen::VectorXd::LinSpaced(n, -2.0, 2.0);
  p.y.resize(n);
  double sum_a = 0, sum_a2 = 0, reported_var_a = 0;
  for (int t = 0; t < trials; ++t) {
    for (int i = 0; i < n; ++i) p.y[i] = 0.8 * p.x[i] + 0.1 + noise(rng);
    IrlsOptions opts;
    opts.estimator.scale_floor = 1e-6;
    const auto fit = SolveIrls(p, LineFit::State(0.0, 0.0), opts);
    sum_a += fit.x[0];
    sum_a2 += fit.x[0] * fit.x[0];
    reported_var_a += fit.Covariance()(0, 0) / trials;
  }
  const double mean = sum_a / trials;
  const double sample_var = sum_a2 / trials - mean * mean;
  EXPECT_NEAR(mean, 0.8, 4.0 * std::sqrt(sample_var / trials));
  EXPECT_NEAR(std::sqrt(reported_var_a / sample_var), 1.0, 0.12);
}

TEST(Irls, ValidateNamesTheBadOption) {
  IrlsOptions o;
  o.max_iterations = 0;
  EXPECT_NE(o.Validate().error().ToString().find("max_iterations"), std::string::npos);
  o = IrlsOptions{};
  o.estimator.tukey_c = -1;
  EXPECT_NE(o.Validate().error().ToString().find("tukey_c"), std::string::npos);
}

}  // namespace
}  // namespace homing::core
