// The tracker's modalities and the one optimizer: every modality's Jacobian against a
// central finite difference of its own residuals (pinhole with distortion and CAHVOR),
// the KLT modality's tracking and back-projection against the renderer's ground truth,
// and the optimizer combining modalities (KLT alone recovers a pose; a non-finite
// Jacobian is a failure, never "converged").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "homing/core/camera_conversion.hpp"
#include "homing/tracker/edge/edge_modality.hpp"
#include "homing/tracker/klt/klt_modality.hpp"
#include "homing/tracker/pose_optimizer.hpp"
#include "satellite_world.hpp"

namespace homing::tracker {
namespace {

using core::SE3;
using core::Vec3;

// d r / d delta by central differences of r(exp(delta) cMo), against the analytic J.
double WorstJacobianError(const Modality& m, const SE3& cMo) {
  Eigen::VectorXd r0, rp, rm;
  PoseJacobian J, unused;
  m.Linearize(cMo, r0, J);
  EXPECT_GT(r0.size(), 20);
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) {
    const core::Twist d = core::Twist::Unit(k) * h;
    m.Linearize(SE3::Exp(d) * cMo, rp, unused);
    m.Linearize(SE3::Exp(-d) * cMo, rm, unused);
    const Eigen::VectorXd fd = (rp - rm) / (2 * h);
    // Relative to the column's size: px per rad (or per m) run into the thousands.
    worst = std::max(worst, (fd - J.col(k)).cwiseAbs().maxCoeff() / std::max(1.0, J.col(k).cwiseAbs().maxCoeff()));
  }
  return worst;
}

core::Camera Cahvor() {
  core::PinholeCamera pin = test::LabCameraWithDistortion();
  pin.distortion.k1 = -0.15;
  auto m = core::PinholeToCahvor(pin, SE3());
  m->O = Vec3(0.01, -0.005, 1.0).normalized();
  return *m;
}

cv::Mat Float(const cv::Mat& image) {
  cv::Mat f;
  image.convertTo(f, CV_32F);
  return f;
}

TEST(ModalityJacobian, EdgeResidualsMatchFiniteDifferences) {
  const test::SatelliteWorld w = test::MakeSatelliteWorld();
  const SE3 cMo = test::CameraLookingAt(Vec3(0.2, -0.1, 0.7), Vec3::Zero());
  for (const core::Camera& camera : {core::Camera(test::LabCameraWithDistortion()), Cahvor()}) {
    edge::EdgeModality m(models::BuildSatelliteFarModel(w.params), {}, camera, &w.scene);
    // Correspondences from a slightly wrong pose, so the residuals are not all ~0.
    const SE3 start = SE3::Exp((core::Twist() << 0.001, -0.001, 0.002, 0.002, 0.001, -0.002).finished()) * cMo;
    m.ComputeCorrespondences(Float(test::RenderSatellite(w, camera, cMo, 1)), start);
    const double worst = WorstJacobianError(m, start);
    std::printf("edge modality (%s): %d residuals, worst Jacobian error %.2e\n", std::string(camera.Name()).c_str(),
                m.CorrespondenceCount(), worst);
    EXPECT_LT(worst, 1e-5);
  }
}

TEST(ModalityJacobian, KltResidualsMatchFiniteDifferences) {
  const test::SatelliteWorld w = test::MakeSatelliteWorld();
  const SE3 cMo0 = test::CameraLookingAt(Vec3(0.1, -0.05, 0.6), Vec3::Zero());
  const SE3 cMo1 = SE3::Exp((core::Twist() << 0.002, 0.001, -0.004, 0.003, -0.002, 0.004).finished()) * cMo0;
  for (const core::Camera& camera : {core::Camera(test::LabCameraWithDistortion()), Cahvor()}) {
    klt::KltModality m({}, camera, std::shared_ptr<const models::RayScene>(std::shared_ptr<void>(), &w.scene));
    m.EndFrame(Float(test::RenderSatellite(w, camera, cMo0, 1)), cMo0);  // detects
    m.ComputeCorrespondences(Float(test::RenderSatellite(w, camera, cMo1, 1)), cMo0);
    ASSERT_GT(m.points().size(), 30u) << camera.Name();
    const double worst = WorstJacobianError(m, cMo0);
    std::printf("klt modality (%s): %zu points, worst Jacobian error %.2e\n", std::string(camera.Name()).c_str(),
                m.points().size(), worst);
    EXPECT_LT(worst, 1e-5);
  }
}

// KLT points follow the true motion: each tracked pixel is within 0.3 px (median) of its
// back-projected point's projection at the true next pose, and the optimizer on KLT
// alone recovers that pose from the previous one.
TEST(KltModality, TracksTheTrueMotionAndRecoversThePose) {
  const test::SatelliteWorld w = test::MakeSatelliteWorld();
  const core::Camera camera = test::LabCameraWithDistortion();
  const SE3 cMo0 = test::CameraLookingAt(Vec3(0.12, -0.06, 0.55), Vec3::Zero());
  const SE3 cMo1 = SE3::Exp((core::Twist() << 0.003, -0.002, -0.006, 0.004, 0.003, -0.005).finished()) * cMo0;
  klt::KltModality m({}, camera, std::shared_ptr<const models::RayScene>(std::shared_ptr<void>(), &w.scene));
  m.EndFrame(Float(test::RenderSatellite(w, camera, cMo0, 3)), cMo0);
  ASSERT_GT(m.detected_count(), 50);
  m.ComputeCorrespondences(Float(test::RenderSatellite(w, camera, cMo1, 3)), cMo0);
  std::vector<double> errors;
  for (const klt::KltPoint& p : m.points()) errors.push_back((*camera.ProjectPoint(cMo1 * p.point_o) - p.pixel).norm());
  ASSERT_GT(errors.size(), 40u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double median = errors[errors.size() / 2];
  const ResidualBlock* const one[] = {&m};
  const PoseSolution s = OptimizePose(one, cMo0, {.max_iterations = 20, .convergence_px = 1e-4});
  const auto e = core::PoseDifference(s.pose, cMo1);
  // The rotation error against the optimizer's own covariance (3 sigma of its worst axis).
  const double sigma_rad = std::sqrt(s.covariance.bottomRightCorner<3, 3>().diagonal().maxCoeff());
  std::printf("klt: %zu tracked of %d, median error %.3f px; pose from KLT alone %.3f mm, %.4f deg (sigma %.4f deg)\n",
              m.points().size(), m.detected_count(), median, 1e3 * e.translation_m, e.rotation_rad / core::kDeg,
              sigma_rad / core::kDeg);
  EXPECT_LT(median, 0.3);
  EXPECT_TRUE(s.converged);
  EXPECT_LT(e.translation_m, 0.5e-3);  // 0.1 % of 0.55 m
  EXPECT_LT(e.rotation_rad, 0.25 * core::kDeg);
  EXPECT_LT(e.rotation_rad, 3.0 * sigma_rad);
}

// A residual block whose Jacobian is not finite: the optimizer reports a failure.
class BrokenModality final : public ResidualBlock {
 public:
  std::string_view Name() const override { return "broken"; }
  void Linearize(const SE3&, Eigen::VectorXd& r, PoseJacobian& J) const override {
    r = Eigen::VectorXd::Ones(12);
    J = PoseJacobian::Constant(12, 6, std::numeric_limits<double>::infinity());
  }
  const core::MEstimatorParams& Estimator() const override { return estimator_; }
  double StandardDeviation() const override { return 1.0; }
  int CorrespondenceCount() const override { return 12; }

 private:
  core::MEstimatorParams estimator_;
};

TEST(PoseOptimizer, ANonFiniteJacobianIsNeverConverged) {
  BrokenModality broken;
  const ResidualBlock* const one[] = {&broken};
  const SE3 cMo(core::Mat3::Identity(), Vec3(0, 0, 1));
  const PoseSolution s = OptimizePose(one, cMo, {});
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(s.failed);
  EXPECT_TRUE(s.pose.translation().isApprox(cMo.translation()));
}

}  // namespace
}  // namespace homing::tracker
