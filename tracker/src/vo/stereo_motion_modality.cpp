#include "homing/tracker/vo/stereo_motion_modality.hpp"

#include <limits>

#include "homing/core/so3.hpp"

namespace homing::tracker::vo {
namespace {

// Two rows: the camera's reprojection of p against the measured pixel, and d/d delta
// through dp_ddelta (3x6); NaN rows with a zero Jacobian where p has no image.
void Rows(const core::PlacedCamera& cam, const core::Vec3& p, const core::Vec2& measured,
          const Eigen::Matrix<double, 3, 6>& dp_ddelta, Eigen::Index row, Eigen::VectorXd& r, PoseJacobian& J) {
  const auto proj = cam.Project(p);
  if (!proj) {
    r.segment<2>(row).setConstant(std::numeric_limits<double>::quiet_NaN());
    J.middleRows<2>(row).setZero();
    return;
  }
  r.segment<2>(row) = proj->pixel - measured;
  J.middleRows<2>(row) = proj->J_pixel_point * dp_ddelta;
}

}  // namespace

void StereoMotionModality::Linearize(const core::SE3& r1Mr0, Eigen::VectorXd& residuals, PoseJacobian& jacobian) const {
  const auto n = static_cast<Eigen::Index>(matches_.size());
  residuals.resize(8 * n);
  jacobian.resize(8 * n, 6);
  const core::SE3 r0Mr1 = r1Mr0.Inverse();
  const core::Mat3 Rt = r0Mr1.rotation();
  Eigen::Matrix<double, 3, 6> d;
  for (Eigen::Index i = 0; i < n; ++i) {
    const MotionMatch& m = matches_[static_cast<std::size_t>(i)];
    // Forward: q = r1Mr0 p0; exp(delta) q ~ q + v + w x q.
    const core::Vec3 q = r1Mr0 * m.in0.p_f;
    d << core::Mat3::Identity(), -core::Skew(q);
    Rows(cams1_.left, q, m.in1.left_px, d, 8 * i, residuals, jacobian);
    Rows(cams1_.right, q, m.in1.right_px, d, 8 * i + 2, residuals, jacobian);
    // Backward: s = (exp(delta) r1Mr0)^-1 p1 ~ s + R^T (-v + p1 x w).
    const core::Vec3 s = r0Mr1 * m.in1.p_f;
    d << -Rt, Rt * core::Skew(m.in1.p_f);
    Rows(cams0_.left, s, m.in0.left_px, d, 8 * i + 4, residuals, jacobian);
    Rows(cams0_.right, s, m.in0.right_px, d, 8 * i + 6, residuals, jacobian);
  }
}

}  // namespace homing::tracker::vo
