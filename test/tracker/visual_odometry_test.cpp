// Stereo visual odometry against the renderer's truth: two navcam-like pairs of a
// rendered terrain a step apart, the motion recovered from a slipped prediction; the
// motion modality's Jacobian against finite differences; and the fall-back to the
// prediction when the new pair shows nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "homing/core/look_at.hpp"
#include "homing/core/so3.hpp"
#include "homing/sim/renderer.hpp"
#include "homing/sim/rover_world.hpp"
#include "homing/tracker/vo/stereo_motion_modality.hpp"
#include "homing/tracker/vo/visual_odometry.hpp"

namespace homing::tracker::vo {
namespace {

using core::kDeg;

core::PinholeCamera VoNavcam() {
  core::PinholeCamera p;
  p.width_px = 1024, p.height_px = 768;
  p.fx = p.fy = 1290.0;
  p.cx = 511.5, p.cy = 383.5;
  p.distortion.k1 = -0.02;
  return p;
}

// A mast pair 1.5 m up, 0.2 m apart, tilted 35 deg down: rMc of each camera.
core::SE3 CameraOnMast(double y_m) {
  const core::Vec3 eye(0.3, y_m, 1.5);
  const core::Vec3 ahead(std::cos(35 * kDeg), 0.0, -std::sin(35 * kDeg));
  return core::LookAt(eye, eye + ahead, core::Vec3(0, 0, 1));
}

class VisualOdometryOnRenders : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::RoverWorldParams p;
    p.terrain.type = models::TerrainType::kShallowIncline;
    p.terrain.size_m = 24.0;
    p.rocks.push_back(sim::RockPlacement{});
    p.rocks.back().x_m = 1.5, p.rocks.back().y_m = 0.6;
    auto w = sim::RoverWorld::Create(p);
    ASSERT_TRUE(w) << w.error();
    world_ = std::make_unique<sim::RoverWorld>(std::move(*w));
  }

  StereoFrame Pair(const core::SE3& sMr, std::uint64_t frame) const {
    return Pair(sMr, frame, VoNavcam(), CameraOnMast(0.1), CameraOnMast(-0.1));
  }
  StereoFrame Pair(const core::SE3& sMr, std::uint64_t frame, const core::PinholeCamera& cam, const core::SE3& rMl,
                   const core::SE3& rMr) const {
    const sim::Renderer renderer{core::Camera(cam)};
    StereoFrame f;
    sim::SensorModel sensor;
    sensor.seed = 7, sensor.frame_index = 2 * frame;
    renderer.Render(world_->scene(), sMr * rMl, world_->lighting(), sensor).image.convertTo(f.left, CV_32F, 1 / 255.0);
    sensor.frame_index = 2 * frame + 1;
    renderer.Render(world_->scene(), sMr * rMr, world_->lighting(), sensor).image.convertTo(f.right, CV_32F, 1 / 255.0);
    f.left_cam = {core::Camera(cam), rMl.Inverse()};
    f.right_cam = {core::Camera(cam), rMr.Inverse()};
    return f;
  }

  std::unique_ptr<sim::RoverWorld> world_;
};

TEST_F(VisualOdometryOnRenders, RecoversASlippedStepWithinMillimetres) {
  const core::SE3 sMr0 = world_->SettledPose(-3.0, 0.0, 0.0);
  const core::SE3 sMr1 = world_->SettledPose(-2.55, 0.04, 2.0 * kDeg);
  const core::SE3 r1Mr0 = sMr1.Inverse() * sMr0;
  // Wheel odometry: 40 % slip missed and a degree of heading.
  const core::SE3 predicted =
      core::SE3(core::ExpSO3(core::Vec3(0, 0, 1.0 * kDeg)) * r1Mr0.rotation(), 1.4 * r1Mr0.translation());
  const VoParams params;
  const VoKeyframe k0 = MakeKeyframe(Pair(sMr0, 0), params);
  ASSERT_GE(k0.points.size(), 100u);
  const VoUpdate u = UpdateVisualOdometry(k0, Pair(sMr1, 1), predicted, params);
  ASSERT_TRUE(u.converged) << ToString(u.failure);
  const core::SE3 e = u.r1Mr0 * r1Mr0.Inverse();
  double worst_sigmas = 0.0;
  for (int k = 0; k < 6; ++k)
    worst_sigmas = std::max(worst_sigmas, std::abs(e.Log()[k]) / std::sqrt(u.covariance(k, k)));
  std::printf("vo step: %.3f mm, %.4f deg, %d inliers of %d matched, %zu in the keyframe, worst axis %.2f sigma\n",
              1e3 * e.translation().norm(), e.ThetaU().norm() / kDeg, u.inliers, u.matched, k0.points.size(),
              worst_sigmas);
  // Half the 1 % drift target on this 0.45 m step, and a twentieth of a degree.
  // Measured 0.98 mm and 0.014 deg (95 inliers of 110 matched, 173 in the keyframe; with
  // the 11 px stereo template 0.95 mm, 0.018 deg); the sanitizer build's other float reassociation can pick other
  // matches (0.80 mm, 0.021 deg before the correlation kernel's change).
  EXPECT_LT(e.translation().norm(), 0.00225);
  EXPECT_LT(e.ThetaU().norm(), 0.05 * kDeg);
  EXPECT_GE(u.inliers, 40);
  // Its covariance speaks for its error: within 4 sigma on every axis (measured: 3.1 on
  // the worst; the pixel noise is all it models, not the peaks' subpixel bias).
  const core::Twist err = e.Log();
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(u.covariance(k, k))) << k;
  EXPECT_GE(u.next.points.size(), k0.points.size() / 2);
}

// A hazcam pair: wide (100 deg across), low on the body (0.6 m), 45 deg down at the near
// field, 12 cm apart, 640x480; the same step and slipped prediction.
TEST_F(VisualOdometryOnRenders, WorksOnAWideNearFieldHazcamPair) {
  core::PinholeCamera hazcam;
  hazcam.width_px = 640, hazcam.height_px = 480;
  hazcam.fx = hazcam.fy = 0.5 * 640 / std::tan(50 * kDeg);
  hazcam.cx = 319.5, hazcam.cy = 239.5;
  auto mount = [](double y_m) {
    const core::Vec3 eye(0.45, y_m, 0.6), ahead(std::cos(45 * kDeg), 0.0, -std::sin(45 * kDeg));
    return core::LookAt(eye, eye + ahead, core::Vec3(0, 0, 1));
  };
  const core::SE3 sMr0 = world_->SettledPose(-3.0, 0.0, 0.0);
  const core::SE3 sMr1 = world_->SettledPose(-2.7, 0.02, 2.0 * kDeg);
  const core::SE3 r1Mr0 = sMr1.Inverse() * sMr0;
  const core::SE3 predicted =
      core::SE3(core::ExpSO3(core::Vec3(0, 0, 1.0 * kDeg)) * r1Mr0.rotation(), 1.4 * r1Mr0.translation());
  VoParams params;
  params.stereo.match.min_range_m = 0.4;  // the near field
  const VoKeyframe k0 = MakeKeyframe(Pair(sMr0, 0, hazcam, mount(0.06), mount(-0.06)), params);
  ASSERT_GE(k0.points.size(), 100u);
  const VoUpdate u = UpdateVisualOdometry(k0, Pair(sMr1, 1, hazcam, mount(0.06), mount(-0.06)), predicted, params);
  ASSERT_TRUE(u.converged) << ToString(u.failure);
  const core::SE3 e = u.r1Mr0 * r1Mr0.Inverse();
  std::printf("hazcam step: %.3f mm, %.4f deg, %d inliers of %d matched, %zu in the keyframe\n",
              1e3 * e.translation().norm(), e.ThetaU().norm() / kDeg, u.inliers, u.matched, k0.points.size());
  // 1 % of the 0.3 m step (the drift target); measured 1.01 mm (0.34 %), 0.009 deg,
  // 93 inliers: a wide lens sees 0.21 deg per pixel where the navcam sees 0.044.
  EXPECT_LT(e.translation().norm(), 0.003);
  EXPECT_LT(e.ThetaU().norm(), 0.05 * kDeg);
}

TEST_F(VisualOdometryOnRenders, FallsBackToThePredictionWhenThePairShowsNothing) {
  const core::SE3 sMr0 = world_->SettledPose(-3.0, 0.0, 0.0);
  const VoKeyframe k0 = MakeKeyframe(Pair(sMr0, 0), VoParams{});
  StereoFrame blank = Pair(sMr0, 1);
  blank.left.setTo(0.3), blank.right.setTo(0.3);  // the lens cap on
  const core::SE3 predicted(core::Mat3::Identity(), core::Vec3(-0.3, 0, 0));
  const VoUpdate u = UpdateVisualOdometry(k0, blank, predicted, VoParams{});
  EXPECT_FALSE(u.converged);
  EXPECT_EQ(u.failure, VoFailure::kTooFewPoints);
  EXPECT_TRUE(u.r1Mr0.translation().isApprox(predicted.translation()));
}

TEST(StereoMotionModality, JacobianMatchesFiniteDifferences) {
  const StereoCameras cams{{core::Camera(VoNavcam()), CameraOnMast(0.1).Inverse()},
                           {core::Camera(VoNavcam()), CameraOnMast(-0.1).Inverse()}};
  const core::SE3 r1Mr0(core::ExpSO3(core::Vec3(0.01, -0.02, 0.05)), core::Vec3(-0.4, 0.03, 0.01));
  std::vector<MotionMatch> matches;
  for (const core::Vec3& p0 : {core::Vec3(3.0, 0.5, 0.0), core::Vec3(4.0, -1.0, 0.2), core::Vec3(2.5, 0.1, -0.1)}) {
    MotionMatch m;
    m.in0.p_f = p0, m.in1.p_f = r1Mr0 * p0 + core::Vec3(0.01, 0, 0);
    m.in0.left_px = m.in0.right_px = m.in1.left_px = m.in1.right_px = core::Vec2(500, 400);
    matches.push_back(m);
  }
  const StereoMotionModality modality(cams, cams, matches, 0.3, {});
  Eigen::VectorXd r, rp, rm;
  PoseJacobian J, unused;
  modality.Linearize(r1Mr0, r, J);
  ASSERT_EQ(r.size(), 24);
  ASSERT_TRUE(r.allFinite());
  constexpr double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    core::Twist d = core::Twist::Zero();
    d[k] = h;
    modality.Linearize(core::SE3::Exp(d) * r1Mr0, rp, unused);
    modality.Linearize(core::SE3::Exp(-d) * r1Mr0, rm, unused);
    const Eigen::VectorXd numeric = (rp - rm) / (2 * h);
    EXPECT_LT((numeric - J.col(k)).norm(), 1e-4 * (1.0 + numeric.norm())) << k;
  }
}

}  // namespace
}  // namespace homing::tracker::vo
