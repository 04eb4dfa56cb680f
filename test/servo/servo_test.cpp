// The servo laws in simulation with a perfect pose: with the exact interaction matrix the
// error of the 2 1/2 D law decays as e(t) = e0 exp(-lambda t) (seed 004 eq. 3), every
// component at once; PBVS and IBVS converge to the same desired pose; the adaptive gain
// is ViSP's curve.
#include <gtest/gtest.h>

#include <cmath>

#include "homing/core/so3.hpp"
#include "homing/servo/approach_planner.hpp"
#include "homing/servo/proportional_steering.hpp"
#include "homing/servo/servo_law.hpp"

namespace homing::servo {
namespace {

// The camera moves with twist v (camera frame) for dt: c'Mo = Exp(-v dt) cMo.
core::SE3 Move(const core::SE3& cMo, const core::Twist& v, double dt) { return core::SE3::Exp(-v * dt) * cMo; }

TEST(TwoHalfD, ErrorDecaysExponentially) {
  const core::SE3 cdMo(core::ExpSO3(core::Vec3(0, 0, 0.0)), core::Vec3(0, 0, 0.135));
  core::SE3 cMo(core::ExpSO3(core::Vec3(0.1, -0.15, 0.6)), core::Vec3(0.05, -0.03, 0.62));
  const double lambda = 0.5, dt = 1e-3;
  const Gain g = Gain::Constant(lambda);
  const Eigen::VectorXd e0 = TwoHalfDServo(cMo, cdMo, core::Vec3::Zero(), g).error;
  double worst = 0.0;
  for (int k = 1; k <= 6000; ++k) {
    const ServoOutput out = TwoHalfDServo(cMo, cdMo, core::Vec3::Zero(), g);
    cMo = Move(cMo, out.v, dt);
    if (k % 500 == 0) {
      const Eigen::VectorXd e = TwoHalfDServo(cMo, cdMo, core::Vec3::Zero(), g).error;
      const Eigen::VectorXd expected = e0 * std::exp(-lambda * k * dt);
      worst = std::max(worst, (e - expected).cwiseAbs().maxCoeff() / e0.cwiseAbs().maxCoeff());
    }
  }
  std::printf("2 1/2 D: max deviation from e0 exp(-lambda t) over 6 s: %.2e of |e0|\n", worst);
  EXPECT_LT(worst, 1e-3);  // first-order integration at 1 kHz
}

TEST(ServoLaws, PbvsAndIbvsReachTheDesiredPose) {
  const core::SE3 cdMo(core::Mat3::Identity(), core::Vec3(0, 0, 0.3));
  const std::vector<core::Vec3> pts = {{-0.05, -0.05, 0}, {0.05, -0.05, 0}, {0.05, 0.05, 0}, {-0.05, 0.05, 0}};
  for (int law = 0; law < 2; ++law) {
    core::SE3 cMo(core::ExpSO3(core::Vec3(0.1, -0.1, 0.4)), core::Vec3(0.03, -0.02, 0.5));
    for (int k = 0; k < 3000; ++k) {
      const ServoOutput out = law == 0 ? PositionBasedServo(cMo, cdMo, Gain::Constant(1.0))
                                       : ImageBasedServo(cMo, cdMo, pts, Gain::Constant(1.0));
      cMo = Move(cMo, out.v, 0.01);
    }
    const auto d = core::PoseDifference(cMo, cdMo);
    EXPECT_LT(d.translation_m, 1e-6) << law;
    EXPECT_LT(d.rotation_rad, 1e-6) << law;
  }
}

TEST(Gain, AdaptiveGainIsViSPsCurve) {
  const Gain g = Gain::Adaptive(4.0, 0.4, 30.0);
  EXPECT_DOUBLE_EQ(g.At(0.0), 4.0);
  EXPECT_NEAR(g.At(1e6), 0.4, 1e-12);
  EXPECT_NEAR(g.At(0.1), 3.6 * std::exp(-30.0 * 0.1 / 3.6) + 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(Gain::Constant(0.7).At(123.0), 0.7);
}

}  // namespace
}  // namespace homing::servo

namespace homing::servo {
namespace {

TEST(ApproachPlanner, WalksThePhasesOnTheTrackedPose) {
  ApproachGeometry g;
  g.approach_angle_rad = 0.3;
  g.settle_frames = 3;
  ApproachPlanner planner(g);
  ASSERT_EQ(planner.phases().size(), 3u);
  EXPECT_EQ(planner.phase().name, "first_translation");
  // The first goal is on the approach line at the fly-around distance, looking at the centre.
  const core::SE3& goal = planner.phase().cdMo;
  EXPECT_NEAR(goal.translation().norm(), g.flyaround_distance_m, 1e-12);
  EXPECT_NEAR(goal.translation().x(), 0.0, 1e-12);  // the centre on the optical axis
  // Two frames at the goal, one the tracker does not vouch for (lost or uncertain), then three:
  // the phase ends on the third settled frame.
  EXPECT_FALSE(planner.Update(goal, true));
  EXPECT_FALSE(planner.Update(goal, true));
  EXPECT_FALSE(planner.Update(goal, false));
  EXPECT_FALSE(planner.Update(goal, true));
  EXPECT_FALSE(planner.Update(goal, true));
  EXPECT_TRUE(planner.Update(goal, true));
  EXPECT_EQ(planner.phase().name, "fly_around");
  for (int i = 0; i < 3; ++i) planner.Update(planner.phase().cdMo, true);
  EXPECT_EQ(planner.phase().name, "final_translation");
  // The dock: 0.3 mm tolerance; 0.5 mm off is not docked.
  const core::SE3 near_dock(planner.phase().cdMo.rotation(),
                            planner.phase().cdMo.translation() + core::Vec3(0.0005, 0, 0));
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(planner.Update(near_dock, true));
  for (int i = 0; i < 3; ++i) planner.Update(planner.phase().cdMo, true);
  EXPECT_TRUE(planner.done());
}

TEST(ApproachPlanner, LimitTwistKeepsTheDirection) {
  core::Twist v;
  v << 0.03, -0.04, 0.0, 0.0, 0.0, 0.2;
  const core::Twist l = LimitTwist(v, 0.01, 1.0);
  EXPECT_NEAR(l.head<3>().norm(), 0.01, 1e-15);
  EXPECT_LT((l.normalized() - v.normalized()).norm(), 1e-15);
  EXPECT_EQ(LimitTwist(v, 1.0, 1.0), v);
}

// Seed 003's law: the mean offset of the features times k1 k2. Two features 30 px and
// 50 px right of a 320 px frame's centre (159.5), k2 = 1.5 mrad per px, k1 = 0.5:
// alpha = 0.5 * 1.5e-3 * 40 = 0.03 rad, to the right; none without features.
TEST(ProportionalSteering, SteersTowardTheFeaturesCentroid) {
  const core::Vec2 f[] = {{189.5, 100.0}, {209.5, 140.0}};
  EXPECT_NEAR(ProportionalSteeringRad(f, 159.5, 0.5, 1.5e-3), 0.03, 1e-12);
  const core::Vec2 left[] = {{59.5, 120.0}};
  EXPECT_NEAR(ProportionalSteeringRad(left, 159.5, 1.0, 1e-3), -0.1, 1e-12);
  EXPECT_EQ(ProportionalSteeringRad({}, 159.5, 1.0, 1e-3), 0.0);
}

}  // namespace
}  // namespace homing::servo
